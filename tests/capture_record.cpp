// `rosemotion record` end to end: the synthetic ground truth through the
// command line and the take file, replay equals the file, SIGINT stops with a
// complete take, SIGKILL loses at most the last 100 ms, bad usage.
#include "capture_support.hpp"
#include "test_util.hpp"

#include "capture/synthetic.hpp"
#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "solve/solver.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <thread>

using namespace rosemotion;
namespace fs = std::filesystem;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");

// Waits (bounded) until the take being recorded holds at least `frames`.
bool wait_for_frames(const std::string& path, std::size_t frames) {
    for (int i = 0; i < 400; ++i) {  // 20 s at most
        std::error_code ec;
        if (fs::exists(path, ec) && fs::file_size(path, ec) > 64) {
            try {
                if (read_take_file(path).take.frames.size() >= frames) return true;
            } catch (const std::exception&) {}
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
}

}  // namespace

TEST_CASE("record: synthetic take through the CLI gives back the known angles") {
    std::string dir = testutil::scratch_dir("record-synthetic");
    const std::string take_path = dir + "/fist.take";
    auto r = testutil::run({testutil::exe(), "record", "--source", "synthetic:fist", "--out", take_path, "--frames",
                            "480", "--hand", "right", "--seed", "3", "--as-fast-as-possible"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("480 frames") != std::string::npos);
    CHECK(r.out.find("stopped: frame count reached") != std::string::npos);
    TakeFileContents c = read_take_file(take_path);
    CHECK(c.recovery.closed);
    CHECK(c.recovery.problems.empty());
    REQUIRE(c.take.frames.size() == 480);
    CHECK(c.metadata.source == "synthetic:fist");
    CHECK(c.metadata.hand == "right");
    CHECK(c.metadata.nominal_rate_hz == 120);
    CHECK(c.metadata.device.find("seed 3") != std::string::npos);
    REQUIRE(c.end.has_value());
    CHECK(c.end->frames_dropped == 0);
    // Host time and device time both kept.
    CHECK(c.take.frames[0].host_time_us > 1600000000000000);
    CHECK(c.take.frames[479].timestamp_us == 3991667);
    SolveResult s = solve(c.take, {});
    capture::SyntheticHand hand(capture::SyntheticMotion::OpenToFist, 3);
    double worst = 0;
    for (int f = 0; f < s.frames(); ++f) {
        auto truth = hand.angles(static_cast<double>(c.take.frames[static_cast<std::size_t>(f)].timestamp_us) * 1e-6);
        for (int n = 0; n < kHandNodes; ++n)
            for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(s.angles(f, n)[k] - truth[n][k]));
    }
    CHECK(worst < 0.01);
    MESSAGE("synthetic via record: largest angle error " << worst << " deg");
    // convert takes it like any recording
    r = testutil::run({testutil::exe(), "convert", take_path, dir + "/fist.bvh"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("480 of 480 frames accepted") != std::string::npos);
}

TEST_CASE("record: --duration is take time, a replay ends with its file and equals it") {
    std::string dir = testutil::scratch_dir("record-replay");
    auto r = testutil::run({testutil::exe(), "record", "--source", "synthetic", "--out", dir + "/d.take", "--duration",
                            "1.5", "--as-fast-as-possible", "--quiet"});
    REQUIRE(r.exit_code == 0);
    TakeFileContents d = read_take_file(dir + "/d.take");
    CHECK(d.take.frames.size() == 181);  // 0 .. 1.5 s at 120 Hz
    CHECK(d.end->stop_reason == "duration reached");
    CHECK(d.take.frames[0].hands.size() == 2);  // --hand both: two synthetic hands

    r = testutil::run(
        {testutil::exe(), "record", "--source", "replay:" + kPinch, "--out", dir + "/p.take", "--as-fast-as-possible"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("stopped: source ended") != std::string::npos);
    TakeFileContents c = read_take_file(dir + "/p.take");
    const Take file = at_take_precision(read_leap_recording(kPinch));
    testutil::require_same_records(c.take.frames, file);
    // A take replays too, and so does a looped replay, with ids and
    // timestamps continuing.
    r = testutil::run({testutil::exe(), "record", "--source", "replay:" + dir + "/p.take", "--out", dir + "/l.take",
                       "--loop", "--frames", "300", "--as-fast-as-possible", "--quiet"});
    REQUIRE(r.exit_code == 0);
    TakeFileContents l = read_take_file(dir + "/l.take");
    REQUIRE(l.take.frames.size() == 300);
    for (std::size_t i = 1; i < 300; ++i) {
        REQUIRE(l.take.frames[i].timestamp_us > l.take.frames[i - 1].timestamp_us);
        REQUIRE(l.take.frames[i].id > l.take.frames[i - 1].id);
    }
    const std::int64_t cycle = l.take.frames[133].timestamp_us - l.take.frames[0].timestamp_us;
    CHECK(cycle > file.frames.back().timestamp_us - file.frames.front().timestamp_us);
    CHECK(l.take.frames[266].timestamp_us - l.take.frames[133].timestamp_us == cycle);
    CHECK(l.take.frames[140].hands[0].palm.position == file.frames[7].hands[0].palm.position);
    bool loop_event = false;
    for (auto& e : l.events) loop_event = loop_event || e.text == "replay: loop 2";
    CHECK(loop_event);
}

TEST_CASE(
    "record: a take recorded from a replay of a recording without carpal positions says its carpals are estimated") {
    // docs/skeleton.md 6.2: the reader estimates the carpal bases of grab
    // (formatVersion 1); the replayed frames carry the flag per hand, the
    // recorder's take keeps it in its hand records, and the take reader,
    // info and every export say so, as for convert of the recording.
    const std::string dir = testutil::scratch_dir("record-carpals");
    const std::string grab = testutil::data("corpus/leap/grab.json.lz");
    auto r = testutil::run({testutil::exe(), "record", "--source", "replay:" + grab, "--out", dir + "/g.take",
                            "--as-fast-as-possible", "--quiet"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    const TakeFileContents c = read_take_file(dir + "/g.take");
    CHECK(c.take.info.carpals_estimated);
    CHECK_FALSE(c.metadata.carpals_estimated);  // the records say it, not the metadata
    int flagged = 0, hands = 0;
    for (const Frame& f : c.take.frames)
        for (const Hand& h : f.hands) {
            flagged += h.carpals_estimated;
            ++hands;
        }
    CHECK(flagged == hands);
    const auto info_take = testutil::run({testutil::exe(), "info", dir + "/g.take"});
    const auto info_rec = testutil::run({testutil::exe(), "info", grab});
    auto line = [](const std::string& out) {
        const auto at = out.find("metacarpals:");
        return at == std::string::npos ? std::string() : out.substr(at, out.find('\n', at) - at);
    };
    std::printf("recording: %s\ntake:      %s\n", line(info_rec.out).c_str(), line(info_take.out).c_str());
    CHECK(line(info_take.out).rfind("metacarpals: estimated", 0) == 0);
    CHECK(line(info_take.out) == line(info_rec.out));  // the same estimate, the same figures
    // The exports of the take carry the note as those of the recording do.
    REQUIRE(testutil::run({testutil::exe(), "convert", dir + "/g.take", dir + "/g.csv"}).exit_code == 0);
    CHECK(read_file(dir + "/g.csv").find("estimated from the tracked phalanges") != std::string::npos);
    REQUIRE(testutil::run({testutil::exe(), "convert", dir + "/g.take", dir + "/ab", "--to", "anybody"}).exit_code ==
            0);
    REQUIRE(testutil::run({testutil::exe(), "convert", grab, dir + "/ab-rec", "--to", "anybody"}).exit_code == 0);
    auto mc = [](const std::string& any) {
        const auto at = any.find("Finger2MCLength = DesignVar(");
        return at == std::string::npos ? 0.0 : std::stod(any.substr(at + 28));
    };
    const double take_mc = mc(read_file(dir + "/ab/FingerLength.any")),
                 rec_mc = mc(read_file(dir + "/ab-rec/FingerLength.any"));
    std::printf("Finger2MCLength: take %.6f m, recording %.6f m\n", take_mc, rec_mc);
    CHECK(take_mc > 0.05);
    CHECK(std::fabs(take_mc - rec_mc) < 1e-6);  // float32 positions of the take
    CHECK(read_file(dir + "/ab/FingerLength.any").find("estimated") != std::string::npos);
    // A replay of a recording with carpal positions is not flagged.
    r = testutil::run({testutil::exe(), "record", "--source", "replay:" + kPinch, "--out", dir + "/p.take",
                       "--as-fast-as-possible", "--quiet"});
    REQUIRE(r.exit_code == 0);
    CHECK_FALSE(read_take_file(dir + "/p.take").take.info.carpals_estimated);
    CHECK(line(testutil::run({testutil::exe(), "info", dir + "/p.take"}).out) == "metacarpals: from the recording");
}

TEST_CASE("record: a paced replay never runs ahead of its timestamps") {
    std::string dir = testutil::scratch_dir("record-paced");
    auto r = testutil::run({testutil::exe(), "record", "--source", "replay:" + kPinch, "--out", dir + "/p.take",
                            "--speed", "8", "--quiet"});
    REQUIRE(r.exit_code == 0);
    Take t = read_take_file(dir + "/p.take").take;
    REQUIRE(t.frames.size() == 133);
    // The source releases frame i no earlier than (ts_i - ts_0) / 8 after it
    // started; frame 0 itself may be released late (the thread was not
    // scheduled yet), so allow 50 ms of that. Unpaced, the whole 290 ms
    // would pass in about 1 ms.
    for (const Frame& f : t.frames) {
        const double due_us = static_cast<double>(f.timestamp_us - t.frames[0].timestamp_us) / 8;
        REQUIRE(static_cast<double>(f.host_time_us - t.frames[0].host_time_us) >= due_us - 50000);
    }
    CHECK(t.frames.back().host_time_us - t.frames.front().host_time_us > 200000);
}

TEST_CASE("record: SIGINT stops cleanly with a complete take") {
    std::string dir = testutil::scratch_dir("record-sigint");
    const std::string take_path = dir + "/i.take";
    pid_t pid =
        testutil::spawn({testutil::exe(), "record", "--source", "synthetic:taps", "--rate", "500", "--out", take_path},
                        dir + "/out", dir + "/err");
    REQUIRE(wait_for_frames(take_path, 100));
    kill(pid, SIGINT);
    CHECK(testutil::wait_exit(pid) == 0);
    TakeFileContents c = read_take_file(take_path);
    CHECK(c.recovery.closed);
    CHECK(c.recovery.problems.empty());
    REQUIRE(c.end.has_value());
    CHECK(c.end->stop_reason == "interrupted (SIGINT)");
    CHECK(c.end->frames_recorded == static_cast<std::int64_t>(c.take.frames.size()));
    CHECK(c.take.frames.size() >= 100);
    std::string out = read_file(dir + "/out");
    CHECK(out.find("stopped: interrupted (SIGINT)") != std::string::npos);
    std::string err = read_file(dir + "/err");
    CHECK(err.find("recording " + take_path) != std::string::npos);  // the status line
    CHECK(err.find("tracker: tracking") != std::string::npos);
}

// The writer puts a chunk on disk at least every 50 ms (docs/take-format.md),
// so a kill loses at most the last 100 ms: but only while the writer thread
// gets a core. On a loaded machine (CI's sanitizer stage) a kill can come
// while it waits for one, so the kill is tried up to three times and the
// bound must hold in one of them; every kill must recover a take whose
// frames are all there up to its tail.
TEST_CASE("record: kill -9 loses at most the last 100 ms") {
    std::int64_t best_us = -1;
    std::string take_path;
    for (int attempt = 0; attempt < 3 && !(best_us >= 0 && best_us <= 100000); ++attempt) {
        std::string dir = testutil::scratch_dir("record-kill-" + std::to_string(attempt));
        take_path = dir + "/k.take";
        pid_t pid =
            testutil::spawn({testutil::exe(), "record", "--source", "synthetic", "--rate", "1000", "--out", take_path},
                            dir + "/out", dir + "/err");
        REQUIRE(wait_for_frames(take_path, 600));
        std::this_thread::sleep_for(std::chrono::milliseconds(137));  // somewhere between two flushes
        const std::int64_t killed_at = unix_time_us();
        kill(pid, SIGKILL);
        CHECK(testutil::wait_exit(pid) == 128 + SIGKILL);
        TakeFileContents c = read_take_file(take_path);
        CHECK_FALSE(c.recovery.closed);
        CHECK(c.take.info.warnings.front().find("interrupted take") == 0);
        REQUIRE(c.take.frames.size() >= 600);
        // Every frame before the tail is there, in order...
        for (std::size_t i = 0; i < c.take.frames.size(); ++i)
            REQUIRE(c.take.frames[i].id == static_cast<std::int64_t>(i) + 1);
        // ...and the newest recovered frame arrived at most 100 ms before the kill.
        const std::int64_t lost_us = killed_at - c.take.frames.back().host_time_us;
        MESSAGE("kill -9 (try " << attempt + 1 << "): recovered " << c.take.frames.size() << " frames; newest is "
                                << lost_us / 1000.0 << " ms older than the kill (" << c.recovery.summary() << ")");
        CHECK(lost_us >= 0);
        if (best_us < 0 || lost_us < best_us) best_us = lost_us;
    }
    CHECK(best_us <= 100000);
    // The recovered take converts.
    auto r =
        testutil::run({testutil::exe(), "convert", take_path, fs::path(take_path).parent_path().string() + "/k.bvh"});
    CHECK(r.exit_code == 0);
}

TEST_CASE("record: bad usage and bad sources") {
    std::string dir = testutil::scratch_dir("record-bad");
    auto r = testutil::run({testutil::exe(), "record", "--source", "telepathy", "--out", dir + "/a.take"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("unknown source \"telepathy\"") != std::string::npos);
    r = testutil::run({testutil::exe(), "record", "--source", "synthetic:juggling", "--out", dir + "/a.take"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("unknown synthetic motion") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/a.take"));
    write_file_atomic(dir + "/bad.json", "{\"metadata\": {}, \"frames\": [");
    r = testutil::run({testutil::exe(), "record", "--source", "replay:" + dir + "/bad.json", "--out", dir + "/a.take"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(dir + "/bad.json:1:") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/a.take"));
    write_file_atomic(dir + "/exists.take", "x");
    r = testutil::run({testutil::exe(), "record", "--out", dir + "/exists.take", "--frames", "3"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("already exists (use --force") != std::string::npos);
    CHECK(read_file(dir + "/exists.take") == "x");
    r = testutil::run({testutil::exe(), "record", "--out", dir + "/exists.take", "--frames", "3", "--force",
                       "--as-fast-as-possible"});
    CHECK(r.exit_code == 0);
    CHECK(read_take_file(dir + "/exists.take").take.frames.size() == 3);
}

TEST_CASE("record, devices, bench capture: --help, the capture benchmark prints its figures") {
    for (std::vector<std::string> sub : {std::vector<std::string>{"record"}, {"devices"}, {"bench", "capture"}}) {
        std::vector<std::string> argv{testutil::exe()};
        argv.insert(argv.end(), sub.begin(), sub.end());
        argv.push_back("--help");
        auto r = testutil::run(argv);
        CAPTURE(sub.back());
        CHECK(r.exit_code == 0);
        CHECK(r.out.find("Usage") != std::string::npos);
    }
    // A short run: figures are printed, never asserted against targets here.
    auto r = testutil::run({testutil::exe(), "bench", "capture", "--seconds", "0.3"});
    REQUIRE(r.exit_code == 0);
    for (const char* s : {"300 from the source, 300 recorded", "latency     source -> consumer p50",
                          "bytes per recorded hand frame", "take writer:", "x real time", "pipeline without pacing"})
        CHECK(r.out.find(s) != std::string::npos);
}
