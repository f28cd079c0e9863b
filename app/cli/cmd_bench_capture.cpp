// `rosemotion bench capture`: the synthetic source at 1 kHz in real time
// through the Recorder (capture thread, ring, drain thread, take writer):
// drops, source -> drain latency, bytes per hand frame; then the readers'
// overhead on the capture thread (0 readers, 4 readers polling the latest
// frame at 1 kHz, 4 polling continuously: capture-thread time per frame,
// latencies, drops); then how fast takes are written and how fast the whole
// pipeline runs without pacing, as multiples of real time. Prints figures;
// asserts nothing.
#include "commands.hpp"

#include "capture/recorder.hpp"
#include "capture/synthetic.hpp"
#include "formats/take/take_file.hpp"

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

namespace rosemotion::app {

namespace {

struct CaptureBenchArgs {
    double seconds = 60;
    double reader_seconds = 0;  // 0: min(seconds, 5)
    int readers = 4;
    double rate_hz = 1000;
    std::string workdir;
};

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0;
    std::size_t k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

TakeMetadata bench_metadata(const std::string& source) {
    TakeMetadata m;
    m.source = source;
    m.hand = "right";
    m.start_unix_us = unix_time_us();
    m.start_time = iso8601_utc(m.start_unix_us);
    m.writer = "rosemotion " ROSEMOTION_VERSION " bench";
    return m;
}

struct LiveRun {
    std::int64_t from_source = 0, recorded = 0, dropped = 0, hand_frames = 0, reads = 0, torn = 0;
    double wall_s = 0, work_mean_ns = 0, work_p99_ns = 0, work_max_ns = 0;
    std::vector<double> ring_ms, reader_ms;
};

// The synthetic right hand in real time through a Recorder recording `path`,
// with `readers` threads reading the latest frame (continuously, or 1000
// times a second) and measuring source -> reader latency.
LiveRun run_live(double rate_hz, std::int64_t frames, int readers, bool continuous, const std::string& path) {
    capture::SyntheticOptions so;
    so.rate_hz = rate_hz;
    so.frames = frames;
    so.realtime = true;
    capture::RecorderOptions ro;
    ro.hand = capture::HandChoice::Right;
    LiveRun out;
    out.ring_ms.reserve(static_cast<std::size_t>(frames));
    ro.on_frame = [&out](const capture::CaptureRecord& r) {  // drain thread; read after join()
        out.ring_ms.push_back(static_cast<double>(capture::steady_ns() - r.produced_ns) * 1e-6);
        out.hand_frames += r.header.hand_count;
    };
    capture::Recorder rec(std::make_unique<capture::SyntheticSource>(so), ro);
    capture::RecordingRequest rq;
    rq.path = path;
    rq.metadata = bench_metadata("synthetic:mix");
    rec.start_recording(rq);
    std::atomic<bool> done{false};
    std::vector<std::thread> threads;
    std::vector<std::vector<double>> lat(static_cast<std::size_t>(readers));
    std::vector<std::int64_t> reads(static_cast<std::size_t>(readers), 0), torn(static_cast<std::size_t>(readers), 0);
    for (int i = 0; i < readers; ++i)
        threads.emplace_back([&, i] {
            auto& my = lat[static_cast<std::size_t>(i)];
            my.reserve(static_cast<std::size_t>(frames));
            capture::CaptureRecord r;
            std::uint64_t seen = 0;
            std::int64_t last_id = 0;
            while (!done.load(std::memory_order_relaxed)) {
                const std::uint64_t s = rec.latest_sequence();
                if (s != seen && rec.latest(r)) {
                    seen = s;
                    my.push_back(static_cast<double>(capture::steady_ns() - r.produced_ns) * 1e-6);
                    ++reads[static_cast<std::size_t>(i)];
                    // The synthetic frame k has id k + 1 and is the source's (k+1)-th frame.
                    if (r.header.id != r.source_index || r.header.id < last_id) ++torn[static_cast<std::size_t>(i)];
                    last_id = r.header.id;
                }
                if (continuous)
                    std::this_thread::yield();
                else
                    std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
        });
    const double t0 = now_s();
    rec.start();
    rec.join();
    out.wall_s = now_s() - t0;
    done = true;
    for (auto& t : threads) t.join();
    const capture::RecorderStats st = rec.stats();
    out.from_source = st.capture.frames_from_source;
    out.dropped = st.capture.frames_dropped;
    out.recorded = rec.last_recording() ? rec.last_recording()->frames_recorded : 0;
    out.work_mean_ns = rec.capture_work().mean_ns();
    out.work_p99_ns = rec.capture_work().percentile_ns(0.99);
    out.work_max_ns = static_cast<double>(rec.capture_work().max_ns());
    for (int i = 0; i < readers; ++i) {
        out.reader_ms.insert(out.reader_ms.end(), lat[static_cast<std::size_t>(i)].begin(),
                             lat[static_cast<std::size_t>(i)].end());
        out.reads += reads[static_cast<std::size_t>(i)];
        out.torn += torn[static_cast<std::size_t>(i)];
    }
    return out;
}

// Over 100 lines: four independent sections printed in order, each a block.
int run_bench_capture(const CaptureBenchArgs& a) {
    namespace fs = std::filesystem;
    std::string dir = a.workdir.empty()
                          ? fs::temp_directory_path().string() + "/rosemotion-bench-capture-" + std::to_string(getpid())
                          : a.workdir;
    fs::create_directories(dir);
    const auto frames = static_cast<std::int64_t>(a.seconds * a.rate_hz);
    std::printf("rosemotion bench capture: synthetic right hand (mix) at %g Hz for %g s = %lld frames\n\n", a.rate_hz,
                a.seconds, static_cast<long long>(frames));

    // ---- 1. real time: source -> capture thread -> ring -> drain thread -> take writer
    {
        const std::string path = dir + "/realtime.take";
        fs::remove(path);
        LiveRun r = run_live(a.rate_hz, frames, 0, false, path);
        const double bytes = static_cast<double>(fs::file_size(path));
        const double p50 = percentile(r.ring_ms, 0.50), p99 = percentile(r.ring_ms, 0.99);
        const double worst = r.ring_ms.empty() ? 0 : *std::max_element(r.ring_ms.begin(), r.ring_ms.end());
        const double per_hand = bytes / static_cast<double>(std::max<std::int64_t>(1, r.hand_frames));
        std::printf("real time (%s):\n", path.c_str());
        std::printf(
            "  frames      %lld from the source, %lld recorded, %lld dropped in %.2f s (%.1f frames/s)   "
            "[target: 0 dropped: %s]\n",
            static_cast<long long>(r.from_source), static_cast<long long>(r.recorded),
            static_cast<long long>(r.dropped), r.wall_s, static_cast<double>(r.recorded) / r.wall_s,
            r.dropped == 0 && r.recorded == frames ? "met" : "NOT met");
        std::printf(
            "  latency     source -> consumer p50 %.3f ms, p99 %.3f ms, max %.3f ms   [target p99 <= 2 ms: %s]\n", p50,
            p99, worst, p99 <= 2.0 ? "met" : "NOT met");
        std::printf(
            "  size        %.0f bytes for %lld hand frames = %.1f bytes per recorded hand frame   "
            "[target <= 1200: %s]\n",
            bytes, static_cast<long long>(r.hand_frames), per_hand, per_hand <= 1200 ? "met" : "NOT met");
    }

    // ---- 1b. readers of the latest frame: what they cost the capture thread
    {
        const double rs = a.reader_seconds > 0 ? a.reader_seconds : std::min(a.seconds, 5.0);
        const auto n = static_cast<std::int64_t>(rs * a.rate_hz);
        std::printf(
            "\nlive readers (%g Hz for %g s each, recording a take; capture-thread time per frame = poll "
            "returned -> published and queued):\n",
            a.rate_hz, rs);
        std::printf("  %-28s %10s %10s %10s %12s %12s %8s %14s\n", "readers", "work mean", "work p99", "work max",
                    "ring p99", "reader p99", "drops", "reads/s");
        struct Row {
            const char* name;
            int readers;
            bool continuous;
        };
        const std::string r1k = std::to_string(a.readers) + " polling at 1 kHz";
        const std::string rc = std::to_string(a.readers) + " polling continuously";
        for (Row row : {Row{"none", 0, false}, Row{r1k.c_str(), a.readers, false}, Row{rc.c_str(), a.readers, true}}) {
            const std::string path = dir + "/readers.take";
            fs::remove(path);
            LiveRun r = run_live(a.rate_hz, n, row.readers, row.continuous, path);
            std::printf("  %-28s %7.2f us %7.2f us %7.1f us %9.3f ms %9.3f ms %8lld %14.0f\n", row.name,
                        r.work_mean_ns * 1e-3, r.work_p99_ns * 1e-3, r.work_max_ns * 1e-3, percentile(r.ring_ms, 0.99),
                        row.readers ? percentile(r.reader_ms, 0.99) : 0.0, static_cast<long long>(r.dropped),
                        static_cast<double>(r.reads) / r.wall_s);
            if (row.readers && r.torn)
                std::printf("  !! %lld inconsistent frames seen by readers\n", static_cast<long long>(r.torn));
        }
        std::printf(
            "  (work p99/max: upper bucket edges of a 9 %% histogram; reader p99: source -> reader copy; "
            "on a machine with fewer free cores than threads the readers compete for CPU, not for locks)\n");
    }

    // ---- 2. take writing alone: encode + append + chunked writes + close
    {
        capture::SyntheticOptions so;
        so.rate_hz = a.rate_hz;
        capture::SyntheticSource src(so);
        std::vector<Frame> fr;
        const std::int64_t n = std::min<std::int64_t>(frames, 200000);
        fr.reserve(static_cast<std::size_t>(n));
        for (std::int64_t k = 0; k < n; ++k) fr.push_back(src.frame(k));
        const std::string path = dir + "/write.take";
        fs::remove(path);
        const double t0 = now_s();
        {
            TakeWriter w(path, bench_metadata("synthetic:mix"));
            for (const Frame& f : fr) w.append(f);
            TakeEnd e;
            e.stop_reason = "bench";
            e.frames_recorded = n;
            w.close(e);
        }
        const double wall = now_s() - t0;
        const double take_s = static_cast<double>(n) / a.rate_hz;
        const double mb = static_cast<double>(fs::file_size(path)) / 1e6;
        std::printf(
            "take writer: %lld frames (%.1f s of take at %g Hz, %.1f MB) written in %.3f s = %.0fx real time, "
            "%.0f MB/s\n",
            static_cast<long long>(n), take_s, a.rate_hz, mb, wall, take_s / wall, mb / wall);
    }

    // ---- 3. the whole pipeline without pacing
    {
        capture::SyntheticOptions so;
        so.rate_hz = a.rate_hz;
        so.frames = std::min<std::int64_t>(frames, 200000);
        so.realtime = false;
        capture::RecorderOptions ro;
        ro.hand = capture::HandChoice::Right;
        ro.block_when_full = true;
        capture::Recorder rec(std::make_unique<capture::SyntheticSource>(so), ro);
        const std::string path = dir + "/fast.take";
        fs::remove(path);
        capture::RecordingRequest rq;
        rq.path = path;
        rq.metadata = bench_metadata("synthetic:mix");
        rec.start_recording(rq);
        const double t0 = now_s();
        rec.start();
        rec.join();
        const double wall = now_s() - t0;
        const std::int64_t got = rec.last_recording() ? rec.last_recording()->frames_recorded : 0;
        const double take_s = static_cast<double>(got) / a.rate_hz;
        std::printf(
            "pipeline without pacing (synthesis included): %lld frames in %.3f s = %.0f frames/s = %.1fx "
            "real time at %g Hz\n",
            static_cast<long long>(got), wall, static_cast<double>(got) / wall, take_s / wall, a.rate_hz);
    }
    if (a.workdir.empty()) fs::remove_all(dir);
    return 0;
}

}  // namespace

void add_bench_capture_command(CLI::App& bench, CommandRunner& run) {
    auto* cmd = bench.add_subcommand("capture",
                                     "Synthetic source at 1 kHz through the recorder: drops, latency, bytes per "
                                     "hand frame, live readers' overhead, write rate");
    auto a = std::make_shared<CaptureBenchArgs>();
    cmd->add_option("--seconds", a->seconds, "real-time run length")->check(CLI::PositiveNumber)->capture_default_str();
    cmd->add_option("--rate", a->rate_hz, "synthetic rate, Hz")->check(CLI::Range(1.0, 10000.0))->capture_default_str();
    cmd->add_option("--reader-seconds", a->reader_seconds,
                    "length of each live-reader run (default: --seconds, at most 5)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--readers", a->readers, "reader threads in the live-reader runs")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    cmd->add_option("--workdir", a->workdir, "keep the takes in this folder");
    cmd->callback([&run, a] { run = [a] { return run_bench_capture(*a); }; });
}

}  // namespace rosemotion::app
