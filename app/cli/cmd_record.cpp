// `rosemotion record`: a Recorder (capture thread, drain thread, take
// writer) recording one take from the source's first frame, a live status
// line from its lock-free statistics; SIGINT/SIGTERM (our own handler, this
// command only) stop it cleanly.
#include "commands.hpp"

#include "capture/recorder.hpp"
#include "capture/sources.hpp"
#include "formats/take/take_file.hpp"
#include "util/error.hpp"

#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>
#include <vector>

namespace rosemotion::app {

namespace {

volatile std::sig_atomic_t g_signal = 0;
void record_signal_handler(int sig) { g_signal = sig; }

struct RecordArgs {
    std::string source = "synthetic", out, hand = "both", leapc_library;
    double duration_s = 0, fps = 0, rate_hz = 120, speed = 1;
    std::int64_t frames = 0;
    std::uint64_t seed = 1;
    bool fast = false, loop = false, force = false, quiet = false;
};

capture::HandChoice hand_choice(const std::string& s) {
    return s == "right"  ? capture::HandChoice::Right
           : s == "left" ? capture::HandChoice::Left
                         : capture::HandChoice::Both;
}

// Waits (printing nothing) until the source is open or failed; returns the
// exit status to give up with (2 bad input, 1 other), or 0 when it is open.
int wait_until_open(capture::Recorder& rec, std::uint64_t& cursor, std::vector<capture::RecorderEvent>& early) {
    using K = capture::RecorderEventKind;
    for (;;) {
        bool open = false;
        for (auto& e : rec.events_since(cursor)) {
            if (e.kind == K::Error && !open) {
                print_error("%s", e.text.c_str());
                rec.join();
                return e.bad_input ? 2 : 1;
            }
            open = open || e.kind == K::Open;
            early.push_back(std::move(e));
        }
        if (open) return 0;
        if (rec.stats().finished) {
            print_error("record: the source stopped before it was open");
            return 1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

// Over 100 lines: the steps of one recording (source, request, signals, status
// loop, summary) share the status state; split, each piece would take it all.
int run_record(const RecordArgs& a) {
    namespace fs = std::filesystem;
    using K = capture::RecorderEventKind;
    std::error_code ec;
    if (!a.force && fs::exists(a.out, ec)) {
        print_error("%s already exists (use --force to replace it)", a.out.c_str());
        return 2;
    }
    capture::SourceSettings ss;
    ss.hand = hand_choice(a.hand);
    ss.rate_hz = a.rate_hz;
    ss.seed = a.seed;
    ss.as_fast_as_possible = a.fast;
    ss.speed = a.speed;
    ss.loop = a.loop;
    ss.leapc_library = a.leapc_library;
    std::unique_ptr<capture::FrameSource> source;
    try {
        source = capture::make_source(a.source, ss);
    } catch (const std::invalid_argument& e) {
        print_error("--source %s: %s", a.source.c_str(), e.what());
        return 2;
    }
    capture::RecorderOptions ro;
    ro.hand = ss.hand;
    ro.fps = a.fps;
    ro.block_when_full = !capture::source_is_live(a.source, ss);
    capture::Recorder rec(std::move(source), ro);
    const std::string source_name = rec.source_name();

    // The take starts with the source's first frame: asked for before start().
    capture::RecordingRequest rq;
    rq.path = a.out;
    // Its metadata is the recorder's to fill (source, device, hand, rates, time, host, writer).
    rq.writer.overwrite = a.force;
    rq.max_frames = a.frames;
    rq.max_take_time_s = a.duration_s;
    rq.stop_source_at_limit = true;  // one take: the source's last events belong in it
    rec.start_recording(rq);

    struct sigaction sa {};
    sa.sa_handler = record_signal_handler;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    struct RestoreSignals {
        ~RestoreSignals() {
            signal(SIGINT, SIG_DFL);
            signal(SIGTERM, SIG_DFL);
        }
    } restore;

    rec.start();  // returns at once; the source opens on the capture thread
    std::uint64_t cursor = 0;
    std::vector<capture::RecorderEvent> pending;
    if (int rc = wait_until_open(rec, cursor, pending)) return rc;  // nothing written (the take waits for "open")

    const bool tty = isatty(2);
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    auto last_status = t0;
    std::int64_t status_frames = 0;
    bool stop_sent = false, recording_done = false, status_on_line = false;
    std::string recording_error;
    auto print_status = [&](bool final) {
        const auto now = clock::now();
        const double wall = std::chrono::duration<double>(now - t0).count();
        const double since = std::chrono::duration<double>(now - last_status).count();
        const capture::RecorderStats s = rec.stats();
        const std::int64_t recorded = s.take_frames;
        // The live line shows the recent rate, the final one the average.
        const double rate = final       ? (wall > 0 ? static_cast<double>(recorded) / wall : 0)
                            : since > 0 ? static_cast<double>(recorded - status_frames) / since
                                        : 0;
        char line[256];
        std::snprintf(line, sizeof line, "recording %s: %lld frames, %.1f fps, %lld dropped, %s, %.1f s", a.out.c_str(),
                      static_cast<long long>(recorded), rate, static_cast<long long>(s.take_dropped),
                      to_string(s.capture.tracker), wall);
        if (a.quiet && !final) return;
        if (tty) {
            std::fprintf(stderr, "\r%s\033[K%s", line, final ? "\n" : "");
            status_on_line = !final;
        } else {
            std::fprintf(stderr, "%s\n", line);
        }
        last_status = now;
        status_frames = recorded;
    };
    auto show = [&](const capture::RecorderEvent& e) {
        if (e.kind == K::RecordingFailed) recording_error = e.text;
        if (e.kind == K::RecordingStopped || e.kind == K::RecordingFailed) recording_done = true;
        const bool shown = e.kind == K::Tracker || e.kind == K::Source || e.kind == K::Device || e.kind == K::Error;
        if (!shown || a.quiet) return;
        if (status_on_line) std::fprintf(stderr, "\n");
        status_on_line = false;
        std::fprintf(stderr, "%s%s\n", e.error ? "rosemotion: error: " : "", e.text.c_str());
    };
    for (auto& e : pending) show(e);
    for (;;) {
        const bool finished = rec.stats().finished;
        for (auto& e : rec.events_since(cursor)) show(e);
        if (finished) break;
        if (recording_done && !stop_sent) {
            // The take ended by itself (frame count, duration) or could not be opened.
            rec.stop(recording_error.empty() ? "recording ended" : "recording failed");
            stop_sent = true;
        }
        if (!stop_sent) {
            const double wall = std::chrono::duration<double>(clock::now() - t0).count();
            if (g_signal) {
                rec.stop(g_signal == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)");
                stop_sent = true;
            } else if (a.duration_s > 0 && !ro.block_when_full && wall >= a.duration_s + 1.0) {
                rec.stop_recording("duration reached (wall clock: the source gave fewer frames)");
                rec.stop("duration reached");
                stop_sent = true;
            }
        }
        const double since = std::chrono::duration<double>(clock::now() - last_status).count();
        if (since >= (tty ? 0.25 : 1.0)) print_status(false);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    rec.join();
    for (auto& e : rec.events_since(cursor)) show(e);
    const capture::RecorderStats s = rec.stats();
    std::optional<capture::RecordingSummary> sum = rec.last_recording();
    if (!sum || !sum->started) {
        print_error("%s", sum ? sum->error.c_str() : "no take was written");
        return 1;
    }
    if (!sum->error.empty()) {
        print_error("%s", sum->error.c_str());
        return 1;
    }
    print_status(true);
    std::printf("%s: %lld frames (%.3f s of take time) from %s; stopped: %s; %lld dropped\n", a.out.c_str(),
                static_cast<long long>(sum->frames_recorded),
                static_cast<double>(sum->last_timestamp_us - sum->first_timestamp_us) * 1e-6, source_name.c_str(),
                sum->stop_reason.c_str(), static_cast<long long>(sum->frames_dropped));
    return s.capture.failed ? 1 : 0;
}

}  // namespace

void add_record_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand("record",
                                   "Record a take from a live source, the synthetic hand or a replay "
                                   "(Ctrl-C stops cleanly)");
    auto a = std::make_shared<RecordArgs>();
    cmd->add_option("--source", a->source,
                    "synthetic[:MOTION] (mix, fist, taps, wrist, pronation, thumb, rest), replay:FILE, leapc or "
                    "ws://HOST:PORT")
        ->capture_default_str();
    cmd->add_option("--out", a->out, "the take file to write (.take)")->required();
    cmd->add_option("--duration", a->duration_s, "stop after S seconds of take time")->check(CLI::PositiveNumber);
    cmd->add_option("--frames", a->frames, "stop after N recorded frames")->check(CLI::PositiveNumber);
    cmd->add_option("--fps", a->fps,
                    "frame-rate setting: keep a frame with the chosen hand when it is more than 1/F s "
                    "after the last kept one (default: keep every frame)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--hand", a->hand, "which hands to record")
        ->check(CLI::IsMember({"right", "left", "both"}))
        ->capture_default_str();
    cmd->add_option("--rate", a->rate_hz, "synthetic: frames per second (up to 10000)")->capture_default_str();
    cmd->add_option("--seed", a->seed, "synthetic: seed of the motion's variations")->capture_default_str();
    cmd->add_flag("--as-fast-as-possible", a->fast, "synthetic and replay: no real-time pacing");
    cmd->add_option("--speed", a->speed, "replay: speed factor (2 = twice as fast)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_flag("--loop", a->loop, "replay: start again at the end (stop with Ctrl-C, --duration or --frames)");
    cmd->add_option("--leapc-library", a->leapc_library,
                    "leapc: path of libLeapC.so (default: $LEAPC_LIBRARY, "
                    "$LEAPSDK_INSTALL_LOCATION, the usual install places)");
    cmd->add_flag("--force", a->force, "replace OUT if it exists");
    cmd->add_flag("--quiet", a->quiet, "no status line or events, only the summary");
    cmd->callback([&run, a] { run = [a] { return run_record(*a); }; });
}

}  // namespace rosemotion::app
