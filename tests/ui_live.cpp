// The ui tier, issue 12: the capture panel driven headless with the synthetic
// source, the stand-in libLeapC (tests/leapc_stub) and the npm `ws` Leap
// service (tests/js, as the capture tests start them), recording while
// scripted UI work runs (scrubbing, an export, a stalled frame); the AnyBody
// panel with the stand-in AnyBodyCon (tests/tools/fake_anybodycon.cpp): run,
// cancel, time-out, error lines, no AnyBodyCon, results read back and drawn.
// Screenshots of both compared with baselines (render_support.hpp).
#include "capture_support.hpp"
#include "render_support.hpp"
#include "test_util.hpp"

#include "editor/anybody_panel.hpp"
#include "editor/capture_panel.hpp"
#include "editor/curves_panel.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"

#include "capture/synthetic.hpp"
#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "solve/solver.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

using namespace rosemotion;
using namespace rosemotion::editor;
namespace fs = std::filesystem;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");
const std::string kPinchJson = testutil::data("corpus/leap/pinch-57fps.json");
const std::string kH5 = testutil::data("corpus/anybody/test.anydata.h5");
constexpr double kStep = 1.0 / 60;

// The working folder for a scope (screenshots show relative paths, the same on every machine).
struct InFolder {
    fs::path old = fs::current_path();
    explicit InFolder(const std::string& dir) { fs::current_path(dir); }
    ~InFolder() { fs::current_path(old); }
};

std::unique_ptr<EditorApp> headless_editor(int w = 1280, int h = 720, const std::string& file = kPinch) {
    HostOptions o;
    o.width = w;
    o.height = h;
    o.time_step_s = kStep;
    return std::make_unique<EditorApp>(make_headless_host(o), file);
}

void play(EditorApp& app, const std::string& script, int frames) {
    app.set_script(InputScript::parse(script, "test script"));
    for (int i = 0; i < frames; ++i) REQUIRE(app.frame());
}

// UI frames (paced ~8 ms apart in real time) until `done` or `seconds` pass.
bool frames_until(EditorApp& app, const std::function<bool()>& done, double seconds = 20) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        REQUIRE(app.frame());
        if (done()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(8));
    }
    return false;
}

// Busy UI work while recording: drags across the timeline, an export on the
// worker, and one stalled frame of `stall_ms` (a modal dialog, a slow frame).
void busy_ui(EditorApp& app, const std::string& dir, int stall_ms) {
    const TimelineGeometry& g = app.timeline();
    const float y = (g.y0 + g.y1) * 0.5f;
    std::string s = "mouse " + std::to_string(g.x0 + 10) + " " + std::to_string(y) + "\ndown left\n";
    for (int i = 1; i <= 30; ++i)
        s += "wait 1\nmouse " + std::to_string(g.x0 + (g.x1 - g.x0) * i / 31.0f) + " " + std::to_string(y) + "\n";
    s += "wait 1\nup left\n";
    app.set_script(InputScript::parse(s, "busy"));
    ExportRequest q;
    q.format = ExportFormat::Csv;
    q.out = dir + "/busy.csv";
    q.source_frames = app.range_frames();
    REQUIRE(app.export_panel().start(app.angles_shared(), q));
    for (int i = 0; i < 34; ++i) {
        REQUIRE(app.frame());
        std::this_thread::sleep_for(std::chrono::milliseconds(8));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(stall_ms));  // the UI thread does nothing at all
    app.export_panel().wait();
    CHECK(app.export_panel().error().empty());
}

// Every recorded frame is the synthetic source's frame of that index (take
// precision), and the solver gives the known angles back when the take is
// solved from the source's frame 0 (all angles 0, capture_record.cpp).
void check_synthetic_take(const Take& take, capture::SyntheticOptions o) {
    o.realtime = false;
    capture::SyntheticSource src(o);
    REQUIRE(!take.frames.empty());
    for (std::size_t i = 0; i < take.frames.size(); ++i) {
        const Frame& f = take.frames[i];
        const Frame want = at_take_precision(src.frame(f.id - 1));
        REQUIRE(f.timestamp_us == want.timestamp_us);
        if (i) REQUIRE(f.id == take.frames[i - 1].id + 1);  // consecutive: nothing lost
        testutil::require_same_records({f}, Take{{}, {want}});
    }
    Take with_zero = take;
    with_zero.frames.insert(with_zero.frames.begin(), at_take_precision(src.frame(0)));
    SolveResult r = solve(with_zero, {});
    double worst = 0;
    for (int f = 1; f < r.frames(); ++f) {
        auto truth =
            src.hand().angles(static_cast<double>(with_zero.frames[static_cast<std::size_t>(f)].timestamp_us) * 1e-6);
        for (int n = 0; n < kHandNodes; ++n)
            for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(r.angles(f, n)[k] - truth[n][k]));
    }
    CHECK(worst < 0.01);
    MESSAGE("synthetic take from the editor: largest angle error " << worst << " deg");
}

// One recording at `rate` Hz while the UI is busy; returns the take's path.
std::string record_synthetic(EditorApp& app, const std::string& dir, double rate, int stall_ms) {
    CapturePanel& cp = app.capture();
    app.side_mode() = 1;
    cp.folder = dir;
    cp.form.kind = CaptureSourceKind::Synthetic;
    cp.form.motion = "mix";
    cp.form.rate_hz = rate;
    cp.form.synthetic_hand = capture::HandChoice::Right;
    REQUIRE(cp.start_live());
    REQUIRE(frames_until(app, [&] { return cp.figures().frames > rate / 4; }));
    CHECK(cp.tracker_text() == "tracking");
    play(app, "key R\n", 2);  // R: a dated take in the folder
    CHECK(cp.recording());
    busy_ui(app, dir, stall_ms);
    REQUIRE(frames_until(app, [&] { return cp.stats().take_frames > rate; }));
    const std::string path = cp.take_path();
    CHECK(fs::path(path).parent_path() == fs::path(dir));
    CHECK(fs::path(path).filename().string().rfind("take-", 0) == 0);
    play(app, "key R\n", 2);
    const bool opened = frames_until(app, [&] { return app.source().path() == path; });
    std::string log;
    for (const std::string& l : cp.log()) log += l + "\n";
    INFO(log, "\nerror shown: ", app.error_message(), "\nsource: ", app.source().path());
    REQUIRE(opened);  // opened in the timeline
    return path;
}

}  // namespace

TEST_CASE("ui capture: synthetic 120 Hz recorded while the UI scrubs, exports and stalls, opens in the timeline") {
    const std::string dir = testutil::scratch_dir("ui-capture-120");
    auto app = headless_editor();
    const std::string path = record_synthetic(*app, dir, 120, 400);
    CapturePanel& cp = app->capture();
    REQUIRE(!cp.summaries().empty());
    const capture::RecordingSummary& s = cp.summaries().back();
    CHECK(s.frames_dropped == 0);
    CHECK(s.frames_recorded == s.frames_from_source);
    TakeFileContents c = read_take_file(path);
    CHECK(c.recovery.closed);
    REQUIRE(static_cast<std::int64_t>(c.take.frames.size()) == s.frames_recorded);
    REQUIRE(c.end.has_value());
    CHECK(c.end->frames_dropped == 0);
    CHECK(app->source().frames() == static_cast<int>(c.take.frames.size()));
    capture::SyntheticOptions o;
    o.rate_hz = 120;
    check_synthetic_take(c.take, o);
    CHECK(cp.figures().dropped == 0);
    CHECK(cp.figures().curve_skipped == 0);
    CHECK(cp.figures().rate_hz > 100);
    CHECK(cp.figures().rate_hz < 140);

    // The live curves: the take's first frame is their reference; every
    // sample equals the solve of the source's frames from it.
    const std::int64_t t0 = cp.curve_anchor_timestamp_us();
    REQUIRE(t0 >= 0);
    const int k0 = static_cast<int>(std::llround(static_cast<double>(t0) * 120 / 1e6));
    capture::SyntheticSource src(o);
    Take truth;
    for (int k = k0; k < k0 + static_cast<int>(cp.curve_times().size()); ++k) truth.frames.push_back(src.frame(k));
    SolveResult r = solve(truth, {});
    const CurveKey key = cp.form.curves.front();
    REQUIRE(cp.curve_times().size() > 100);
    for (std::size_t i = 0; i < cp.curve_times().size(); i += 7) {
        CHECK(cp.curve_times()[i] == doctest::Approx(r.times_s[i]).epsilon(1e-9));
        // The live frames are the capture records' floats, the truth is
        // doubles: within 1e-4 degrees (take precision, docs/take-format.md).
        CHECK(std::fabs(cp.curve_values()[0][i] - r.angles(static_cast<int>(i), key.node)[key.axis]) < 1e-4);
    }
    cp.stop_live();
}

TEST_CASE("ui capture: synthetic 1 kHz with a 1-second stall of the UI drops nothing") {
    const std::string dir = testutil::scratch_dir("ui-capture-1k");
    auto app = headless_editor();
    const std::string path = record_synthetic(*app, dir, 1000, 1000);
    const capture::RecordingSummary& s = app->capture().summaries().back();
    CHECK(s.frames_dropped == 0);
    CHECK(s.frames_recorded == s.frames_from_source);
    TakeFileContents c = read_take_file(path);
    REQUIRE(static_cast<std::int64_t>(c.take.frames.size()) == s.frames_recorded);
    CHECK(c.take.frames.size() > 1500);
    capture::SyntheticOptions o;
    o.rate_hz = 1000;
    check_synthetic_take(c.take, o);
    app->capture().stop_live();
}

namespace {

std::string stub_dir(int v) { return std::string(ROSEMOTION_LEAPC_STUB_DIR) + "/leapc-v" + std::to_string(v); }

bool logged(const CapturePanel& cp, const std::string& part) {
    for (const std::string& l : cp.log())
        if (l.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("ui capture: the stand-in libLeapC connects, reports its device, survives a service restart, records") {
    const std::string dir = testutil::scratch_dir("ui-capture-leapc");
    ::setenv("ROSEMOTION_LEAPC_STUB_RECORDING", kPinch.c_str(), 1);
    ::setenv("ROSEMOTION_LEAPC_STUB_RESTART_AFTER", "50", 1);
    ::unsetenv("ROSEMOTION_LEAPC_STUB_NO_SERVICE");
    {
        auto app = headless_editor();
        CapturePanel& cp = app->capture();
        app->side_mode() = 1;
        cp.form.kind = CaptureSourceKind::LeapC;
        cp.form.leapc_library = stub_dir(5) + "/libLeapC.so";
        cp.out_path = dir + "/leapc.take";
        REQUIRE(frames_until(*app, [&] { return cp.device_status().scans > 0; }));
        play(*app, "key R\n", 2);  // no source yet: R starts it and records from its first frame
        CHECK(cp.live());
        const Take file = at_take_precision(read_leap_recording(kPinch));
        auto connections = [&] {
            int n = 0;
            for (const std::string& l : cp.log()) n += l.find("LeapC: connected") != std::string::npos;
            return n;
        };
        // Every frame of the recording, and the second connection after the restart.
        REQUIRE(frames_until(*app, [&] {
            return cp.stats().take_frames >= static_cast<std::int64_t>(file.frames.size()) && connections() >= 2;
        }));
        CHECK(logged(cp, "device attached"));
        CHECK(logged(cp, "connection to the tracking service lost"));
        CHECK(connections() == 2);
        CHECK(cp.device_status().leapc_found);
        play(*app, "key R\n", 2);
        REQUIRE(frames_until(*app, [&] { return app->source().path() == dir + "/leapc.take"; }));
        TakeFileContents c = read_take_file(dir + "/leapc.take");
        CHECK(c.end->frames_dropped == 0);
        REQUIRE(c.take.frames.size() >= file.frames.size());
        // The frames of the stub's recording (LeapC hands bases as quaternions:
        // positions and ids compared, as capture_leapc.cpp does).
        for (std::size_t i = 0; i < file.frames.size(); ++i) {
            const Frame& a = c.take.frames[i];
            const Frame& b = file.frames[i];
            REQUIRE(a.id == b.id);
            REQUIRE(a.timestamp_us == b.timestamp_us);
            REQUIRE(a.hands.size() == b.hands.size());
            for (std::size_t h = 0; h < a.hands.size(); ++h) {
                REQUIRE(a.hands[h].type == b.hands[h].type);
                REQUIRE(a.hands[h].palm.position == b.hands[h].palm.position);
                for (int f = 0; f < 5; ++f)
                    for (int k = 0; k < 4; ++k)
                        REQUIRE(a.hands[h].digits[f].bones[k].next_joint == b.hands[h].digits[f].bones[k].next_joint);
            }
        }
        cp.stop_live();
    }
    ::unsetenv("ROSEMOTION_LEAPC_STUB_RECORDING");
    ::unsetenv("ROSEMOTION_LEAPC_STUB_RESTART_AFTER");
}

namespace {

std::string js_dir() { return std::string(ROSEMOTION_TEST_SOURCE) + "/js"; }

// node leap_ws_server.mjs (as capture_ws.cpp starts it); its port.
struct Server {
    pid_t pid = -1;
    int port = 0;
    ~Server() {
        if (pid > 0) {
            ::kill(pid, SIGTERM);
            int st;
            ::waitpid(pid, &st, 0);
        }
    }
    void start(const std::string& dir) {
        const std::string missing = js_dir() + "/node_modules/ws is missing: run scripts/setup.sh (npm ci in tests/js)";
        REQUIRE_MESSAGE(fs::exists(js_dir() + "/node_modules/ws/package.json"), missing);
        int fds[2];
        REQUIRE(::pipe(fds) == 0);
        const std::string err = dir + "/server.err";
        pid = ::fork();
        REQUIRE(pid >= 0);
        if (pid == 0) {
            ::dup2(fds[1], 1);
            int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            ::dup2(e, 2);
            ::close(fds[0]);
            std::string script = js_dir() + "/leap_ws_server.mjs";
            char* args[] = {const_cast<char*>("node"), script.data(), const_cast<char*>(kPinchJson.c_str()), nullptr};
            ::execvp(args[0], args);
            ::_exit(127);
        }
        ::close(fds[1]);
        std::string line;
        pollfd p{fds[0], POLLIN, 0};
        while (line.find('\n') == std::string::npos && ::poll(&p, 1, 20000) > 0) {
            char buf[256];
            const ssize_t n = ::read(fds[0], buf, sizeof buf);
            if (n <= 0) break;
            line.append(buf, static_cast<std::size_t>(n));
        }
        ::close(fds[0]);
        const std::string why = "the node server did not start: " + read_file(err);
        REQUIRE_MESSAGE(line.find('\n') != std::string::npos, why);
        port = nlohmann::json::parse(line.substr(0, line.find('\n')))["port"].get<int>();
    }
};

}  // namespace

TEST_CASE("ui capture: the npm ws Leap service streams into a take equal to its file") {
    const std::string dir = testutil::scratch_dir("ui-capture-ws");
    Server server;
    server.start(dir);
    auto app = headless_editor();
    CapturePanel& cp = app->capture();
    app->side_mode() = 1;
    cp.form.kind = CaptureSourceKind::WebSocket;
    cp.form.ws_url = "ws://127.0.0.1:" + std::to_string(server.port) + "/v6.json";
    cp.out_path = dir + "/ws.take";
    play(*app, "key R\n", 2);
    const Take file = at_take_precision(read_leap_recording(kPinchJson));
    REQUIRE(
        frames_until(*app, [&] { return cp.stats().take_frames >= static_cast<std::int64_t>(file.frames.size()); }));
    play(*app, "key R\n", 2);
    REQUIRE(frames_until(*app, [&] { return app->source().path() == dir + "/ws.take"; }));
    TakeFileContents c = read_take_file(dir + "/ws.take");
    CHECK(c.end->frames_dropped == 0);
    REQUIRE(c.take.frames.size() == file.frames.size());
    testutil::require_same_records(c.take.frames, file);
    cp.stop_live();
}

TEST_CASE(
    "ui capture: a replayed recording records a take equal to its file, the live view orbits, other live curves") {
    const std::string dir = testutil::scratch_dir("ui-capture-replay");
    auto app = headless_editor();
    CapturePanel& cp = app->capture();
    app->side_mode() = 1;
    cp.form.kind = CaptureSourceKind::Replay;
    cp.form.replay_file = kPinchJson;
    cp.form.speed = 1;
    cp.form.loop = false;
    cp.out_path = dir + "/replay.take";
    CHECK(source_spec(cp.form).rfind("replay:", 0) == 0);
    play(*app, "key R\n", 2);
    REQUIRE(frames_until(*app, [&] { return cp.recording() && cp.framed(); }));  // the live view framed the hand
    // Orbit the live view: a left drag over it turns its camera, not the viewport's.
    const LayoutRects::Rect v = app->layout().viewport;
    auto at = [](float x, float y) { return std::to_string(x) + " " + std::to_string(y); };
    const double az0 = cp.live_camera().azimuth_deg, viewport_az = app->viewport().camera().azimuth_deg;
    play(*app,
         "mouse " + at(v.x + v.w * 0.4f, v.y + v.h * 0.5f) + "\ndown left\nwait 1\nmouse " +
             at(v.x + v.w * 0.6f, v.y + v.h * 0.5f) + "\nwait 1\nup left\n",
         3);
    CHECK(cp.live_camera().azimuth_deg != doctest::Approx(az0));
    CHECK(app->viewport().camera().azimuth_deg == viewport_az);
    // Other live curves: they show the recent past at once (solved again
    // from the rows the cache keeps), each as long as the time axis.
    REQUIRE(frames_until(*app, [&] { return cp.curve_times().size() > 40; }));
    const std::size_t before = cp.curve_times().size();
    const int middle2 = CurvesPanel::node_named("HandMiddle2"), thumb3 = CurvesPanel::node_named("HandThumb3");
    cp.set_curves({{middle2, 0}, {thumb3, 2}, {middle2, 1}});
    CHECK(cp.curve_times().empty());
    play(*app, "", 1);
    REQUIRE(cp.curve_values().size() == 3);
    CHECK(cp.curve_times().size() >= before);
    for (const auto& values : cp.curve_values()) CHECK(values.size() == cp.curve_times().size());
    const Take file = at_take_precision(read_leap_recording(kPinchJson));
    REQUIRE(
        frames_until(*app, [&] { return cp.stats().take_frames >= static_cast<std::int64_t>(file.frames.size()); }));
    play(*app, "key R\n", 2);
    REQUIRE(frames_until(*app, [&] { return app->source().path() == dir + "/replay.take"; }));
    TakeFileContents c = read_take_file(dir + "/replay.take");
    CHECK(c.end->frames_dropped == 0);
    testutil::require_same_records(c.take.frames, file);
    cp.stop_live();
}

TEST_CASE("ui capture: the panel recording matches its baselines (1280x720 and 1920x1080)") {
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
        const std::string dir = testutil::scratch_dir("ui-capture-shot-" + std::to_string(w));
        InFolder in(dir);
        auto app = headless_editor(w, h);
        CapturePanel& cp = app->capture();
        app->side_mode() = 1;
        cp.folder = "takes";
        cp.form.motion = "rest";  // a still hand: the live view and the curves are the same every run
        cp.out_path = "takes/shot.take";
        fs::create_directories("takes");
        REQUIRE(cp.start_live(true));
        REQUIRE(frames_until(*app, [&] { return cp.stats().take_time_s >= 1.2; }));
        app->frame(true);
        const auto res = rendertest::check_baseline("ui_capture_recording_" + std::to_string(w), app->last_capture());
        CHECK_MESSAGE(res.ok, res.message);
        cp.stop_live();
    }
}

// ---- AnyBody ------------------------------------------------------------------------

namespace {

const char* const kMain =
    "// A hand model's main file (test copy)\n"
    "Main = {\n"
    "  AnyBodyStudy Study = {\n"
    "    tEnd = 1.0;\n"
    "    nStep = 150;\n"
    "  };\n"
    "};\n";

struct Env {
    std::vector<std::string> keys;
    void set(const std::string& k, const std::string& v) {
        keys.push_back(k);
        ::setenv(k.c_str(), v.c_str(), 1);
    }
    ~Env() {
        for (auto& k : keys) ::unsetenv(k.c_str());
    }
};

// A model folder with the main file; the panel pointed at it and the stand-in.
std::string model_folder(const std::string& dir) {
    const std::string m = dir + "/model dir";
    fs::create_directories(m);
    write_file_atomic(m + "/HAND.Main.any", kMain);
    return m + "/HAND.Main.any";
}

// The panel's run of the editor's current clip, waited for.
void run_and_wait(EditorApp& app) {
    app.side_mode() = 2;
    REQUIRE(app.frame());  // the panel is drawn (the clip comes from the editor)
    AnyBodyPanel& ab = app.anybody();
    AnyBodyClip c;
    c.model = app.angles_shared();
    c.source = app.source().path();
    const Clip& clip = app.session().clip();
    c.clip_frames = clip.source_frames();
    c.list_in = clip.in();
    c.list_out = clip.out();
    for (int p = 0; p < app.source().frames(); ++p) c.position_time.push_back(app.source().time_s(p));
    ab.run(c);
    REQUIRE(frames_until(
        app, [&] { return !ab.running(); }, 60));
}

}  // namespace

TEST_CASE("ui anybody: Run writes what anybody run --from writes, streams the log, reads the results back") {
    const std::string dir = testutil::scratch_dir("ui-anybody-run");
    Env env;
    env.set("FAKE_ANYBODYCON_H5", kH5);
    auto app = headless_editor();
    AnyBodyPanel& ab = app->anybody();
    ab.form.main = model_folder(dir);
    ab.form.con = ROSEMOTION_FAKE_ANYBODYCON;
    run_and_wait(*app);
    INFO(ab.message());
    REQUIRE(ab.state() == AnyBodyState::Finished);
    CHECK(ab.errors().empty());
    const auto lines = ab.log_lines();
    CHECK(std::any_of(lines.begin(), lines.end(),
                      [](const std::string& l) { return l.find("Macro command") != std::string::npos; }));
    // The files equal those of the command line for the same input.
    const std::string cli = dir + "/cli";
    fs::create_directories(cli);
    write_file_atomic(cli + "/HAND.Main.any", kMain);
    auto r = testutil::run({testutil::exe(), "anybody", "run", "--main", cli + "/HAND.Main.any", "--from", kPinch,
                            "--nstep", "frames", "--anybodycon", ROSEMOTION_FAKE_ANYBODYCON});
    REQUIRE(r.exit_code == 0);
    const fs::path mine = fs::path(ab.model_dir) / "Model" / "InterpolVec";
    int files = 0;
    for (const auto& e : fs::directory_iterator(fs::path(cli) / "Model" / "InterpolVec")) {
        CHECK(read_file(e.path().string()) == read_file((mine / e.path().filename()).string()));
        ++files;
    }
    CHECK(files == 9);
    CHECK(read_file(cli + "/HAND.Main.any") == read_file(ab.form.main));  // nStep = the frames sent
    CHECK(read_file(cli + "/HAND.rosemotion.anymcr") == read_file(ab.macro_path));
    // Results: the study output's series, listed, shown on the timeline and saved.
    REQUIRE(ab.results().has_value());
    CHECK(ab.series_items().size() > 20);
    REQUIRE(ab.show_series("Main.MyStudy.Output.Ekin"));
    REQUIRE(ab.show_series("Main.MyStudy.Output.Model.EllipsDist1.Pos"));
    CHECK(ab.export_csv(dir + "/results.csv"));
    r = testutil::run({testutil::exe(), "anybody", "results", ab.h5_path, "--series", "Main.MyStudy.Output.Ekin",
                       "--series", "Main.MyStudy.Output.Model.EllipsDist1.Pos", "--csv", dir + "/cli.csv"});
    REQUIRE(r.exit_code == 0);
    CHECK(read_file(dir + "/results.csv") == read_file(dir + "/cli.csv"));
}

namespace {

// In/out at clip positions a and b (I and O keys at the playhead).
void set_in_out(EditorApp& app, int a, int b) {
    app.transport().seek_frame(a, app.source());
    play(app, "key I\n", 2);
    app.transport().seek_frame(b, app.source());
    play(app, "key O\n", 2);
    REQUIRE(app.session().clip().in() == a);
    REQUIRE(app.session().clip().out() == b);
}

// Pixels of the AnyBody plot that are drawn in a series colour (not grey).
long coloured(const render::Image& img, const LayoutRects::Rect& r) {
    long n = 0;
    for (int y = static_cast<int>(r.y); y < static_cast<int>(r.y + r.h); ++y)
        for (int x = static_cast<int>(r.x); x < static_cast<int>(r.x + r.w); ++x) {
            const auto* p = img.pixel(x, y);
            const int mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
            n += mx > 80 && mx - mn > 0.4 * mx;
        }
    return n;
}

}  // namespace

TEST_CASE("ui anybody: the results of the in/out range are drawn on the timeline at the frames sent") {
    const std::string dir = testutil::scratch_dir("ui-anybody-range");
    Env env;
    env.set("FAKE_ANYBODYCON_H5", kH5);
    env.set("ROSEMOTION_ANYBODYCON", ROSEMOTION_FAKE_ANYBODYCON);  // found as the CLI finds it
    InFolder in(dir);
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
        auto app = headless_editor(w, h);
        AnyBodyPanel& ab = app->anybody();
        fs::remove_all("model dir");
        model_folder(".");
        ab.form.main = "model dir/HAND.Main.any";
        set_in_out(*app, 20, 119);
        run_and_wait(*app);
        INFO(ab.message());
        REQUIRE(ab.state() == AnyBodyState::Finished);
        // Every frame sent lies in the range, in order; the first at the in point.
        const auto& t = ab.sent_times();
        REQUIRE(static_cast<int>(t.size()) == ab.frames_sent);
        CHECK(t.front() >= app->source().time_s(20));
        CHECK(t.back() <= app->source().time_s(119));
        CHECK(std::is_sorted(t.begin(), t.end()));
        // 100 study steps over the frames sent: the first and last at its ends.
        CHECK(ab.step_time(0, 100) == t.front());
        CHECK(ab.step_time(99, 100) == doctest::Approx(t.back()));
        REQUIRE(ab.show_series("Main.MyStudy.Output.Ekin"));
        REQUIRE(ab.show_series("Main.MyStudy.Output.Model.EllipsDist1.Pos"));
        REQUIRE(app->frame(true));
        REQUIRE(app->frame(true));
        REQUIRE(ab.has_plot());
        const LayoutRects::Rect p = ab.plot();
        // Drawn only between the in and out points' x.
        const TimelineGeometry& g = app->timeline();
        const float xa = g.x_of(t.front()), xb = g.x_of(t.back());
        // Under the legend (its first lines), nothing before the in point.
        CHECK(coloured(app->last_capture(), {p.x, p.y + p.h * 0.4f, xa - p.x - 2, p.h * 0.6f}) == 0);
        CHECK(coloured(app->last_capture(), {xa, p.y + p.h * 0.25f, xb - xa, p.h * 0.75f}) > 200);
        CHECK(coloured(app->last_capture(), {xb + 3, p.y, g.x1 - xb - 3, p.h}) == 0);
        const auto res = rendertest::check_baseline("ui_anybody_results_" + std::to_string(w), app->last_capture());
        CHECK_MESSAGE(res.ok, res.message);
    }
}

TEST_CASE("ui anybody: Cancel stops AnyBodyCon, the time limit applies, ERROR lines are shown") {
    const std::string dir = testutil::scratch_dir("ui-anybody-stop");
    auto app = headless_editor();
    AnyBodyPanel& ab = app->anybody();
    ab.form.main = model_folder(dir);
    ab.form.con = ROSEMOTION_FAKE_ANYBODYCON;
    SUBCASE("cancel") {
        Env env;
        env.set("FAKE_ANYBODYCON_SLEEP", "30");
        app->side_mode() = 2;
        REQUIRE(app->frame());
        const auto t0 = std::chrono::steady_clock::now();
        AnyBodyClip c;
        c.model = app->angles_shared();
        c.source = app->source().path();
        c.clip_frames = app->session().clip().source_frames();
        REQUIRE(ab.run(c));
        REQUIRE(frames_until(*app, [&] { return !ab.log_lines().empty(); }));
        CHECK(ab.running());
        ab.cancel();
        REQUIRE(frames_until(
            *app, [&] { return !ab.running(); }, 10));
        CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));
        CHECK(ab.process_result().cancelled);
        CHECK(ab.message().find("cancelled") != std::string::npos);
    }
    SUBCASE("time limit") {
        Env env;
        env.set("FAKE_ANYBODYCON_SLEEP", "30");
        ab.form.timeout_s = 1;
        run_and_wait(*app);
        CHECK(ab.process_result().timed_out);
        CHECK(ab.message() == "AnyBodyCon did not finish within 1 s and was stopped");
    }
    SUBCASE("error lines") {
        Env env;
        env.set("FAKE_ANYBODYCON_ERROR", "1");
        run_and_wait(*app);
        CHECK(ab.state() == AnyBodyState::Failed);
        REQUIRE(!ab.errors().empty());
        CHECK(ab.errors().front().rfind("ERROR", 0) == 0);
        CHECK(ab.message().find("error(s)") != std::string::npos);
    }
}

TEST_CASE("ui anybody: without AnyBodyCon the files and the macro are written and the command is shown") {
    const std::string dir = testutil::scratch_dir("ui-anybody-none");
    const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
    const std::string home = std::getenv("HOME") ? std::getenv("HOME") : "";
    ::setenv("PATH", "/usr/bin:/bin", 1);
    ::setenv("HOME", dir.c_str(), 1);
    ::unsetenv("ROSEMOTION_ANYBODYCON");
    ::unsetenv("WINEPREFIX");
    {
        auto app = headless_editor();
        AnyBodyPanel& ab = app->anybody();
        ab.form.main = model_folder(dir);
        run_and_wait(*app);
        CHECK(ab.state() == AnyBodyState::NoAnyBodyCon);
        CHECK(ab.message().find("No AnyBodyCon") != std::string::npos);
        CHECK(fs::exists(ab.macro_path));
        CHECK(fs::exists(fs::path(ab.model_dir) / "Model" / "InterpolVec" / "Finger2.any"));
        CHECK(ab.command().find("AnyBodyCon.exe -m HAND.rosemotion.anymcr") != std::string::npos);
        CHECK(read_file(ab.form.main).find("nStep = " + std::to_string(ab.frames_sent) + ";") != std::string::npos);
    }
    ::setenv("PATH", path.c_str(), 1);
    ::setenv("HOME", home.c_str(), 1);
}

TEST_CASE("ui live: the takes folder, the AnyBody main file and AnyBodyCon are kept in the settings") {
    const std::string dir = testutil::scratch_dir("ui-live-settings");
    EditorSettings st;
    st.settings_path = dir + "/settings.json";
    HostOptions o;
    o.time_step_s = kStep;
    {
        EditorApp app(make_headless_host(o), kPinch, st);
        app.capture().folder = dir + "/my takes";
        app.anybody().form.main = dir + "/HAND.Main.any";
        app.anybody().form.con = "/opt/AnyBodyCon";
        REQUIRE(app.frame());
        REQUIRE(app.frame());
    }
    const EditorPrefs p = load_prefs(st.settings_path);
    CHECK(p.capture_folder == dir + "/my takes");
    CHECK(p.anybody_main == dir + "/HAND.Main.any");
    CHECK(p.anybody_con == "/opt/AnyBodyCon");
    EditorApp again(make_headless_host(o), kPinch, st);
    CHECK(again.capture().folder == dir + "/my takes");
    CHECK(again.anybody().form.main == dir + "/HAND.Main.any");
    CHECK(again.anybody().form.con == "/opt/AnyBodyCon");
}
