// `rosemotion bench editor --capture`: the editor recording synthetic frames
// (issue 12), on the real editor code in the headless host (OSMesa,
// llvmpipe). Per rate: a bare Recorder without readers first (the capture
// thread's own cost), then the editor with the capture panel live and
// recording while the UI paces itself at 60 Hz, scrubs the timeline and
// exports; it prints the frames dropped (goal 0), the UI frame time p99
// (goal <= 16.7 ms), the source-to-screen latency p99 (the frame shown,
// from the source delivering it to the end of the UI frame that drew it;
// goal <= one UI frame + 5 ms) and the capture thread's time per frame with
// and without the UI reading (the readers' overhead on it).
#include "editor/capture_panel.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"

#include "capture/recorder.hpp"
#include "capture/sources.hpp"
#include "formats/take/take_file.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

namespace rosemotion::editor {

namespace {

double pct(std::vector<double> v, double p) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

double now_ms() {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The capture thread's time per frame of a Recorder that nobody reads.
void bare_recorder(double rate, double seconds, double& p50_us, double& p99_us) {
    capture::SourceSettings ss;
    ss.rate_hz = rate;
    capture::RecorderOptions ro;
    capture::Recorder rec(capture::make_source("synthetic:mix", ss), ro);
    rec.start();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    rec.stop();
    rec.join();
    p50_us = rec.capture_work().percentile_ns(0.5) / 1e3;
    p99_us = rec.capture_work().percentile_ns(0.99) / 1e3;
}

// A drag across the timeline over `frames` UI frames (the busy UI).
std::string drag_script(const TimelineGeometry& g, int frames) {
    const float y = (g.y0 + g.y1) * 0.5f;
    std::string s = "mouse " + std::to_string(g.x0 + 2) + " " + std::to_string(y) + "\ndown left\n";
    for (int i = 1; i < frames; ++i)
        s += "wait 1\nmouse " + std::to_string(g.x0 + (g.x1 - g.x0) * static_cast<float>(i % 60) / 60) + " " +
             std::to_string(y) + "\n";
    return s + "wait 1\nup left\n";
}

void bench_rate(int w, int h, double rate, double seconds, const std::string& dir) {
    double bare50 = 0, bare99 = 0;
    bare_recorder(rate, std::min(seconds, 3.0), bare50, bare99);
    HostOptions o;
    o.width = w;
    o.height = h;
    o.time_step_s = 1.0 / 60;
    EditorApp app(make_headless_host(o), bundled_recording());
    app.side_mode() = 1;
    app.curves_shown() = true;
    CapturePanel& cp = app.capture();
    cp.form.rate_hz = rate;
    cp.out_path = dir + "/bench-" + std::to_string(static_cast<int>(rate)) + ".take";
    std::filesystem::remove(cp.out_path);
    cp.start_live(true);
    std::vector<double> frame_ms, latency_ms;
    const double end = now_ms() + seconds * 1000;
    int n = 0;
    while (now_ms() < end) {
        if (n % 120 == 0) app.set_script(InputScript::parse(drag_script(app.timeline(), 100), "drag"));
        if (n == 60) {  // an export on the worker while recording
            ExportRequest q;
            q.format = ExportFormat::Csv;
            q.out = dir + "/bench-export.csv";
            q.source_frames = app.range_frames();
            app.export_panel().start(app.angles_shared(), q);
        }
        const double t0 = now_ms();
        app.frame();
        const double t1 = now_ms();
        frame_ms.push_back(t1 - t0);
        if (cp.figures().shown_produced_ns > 0)
            latency_ms.push_back(static_cast<double>(capture::steady_ns() - cp.figures().shown_produced_ns) * 1e-6);
        const double left = 1000.0 / 60 - (t1 - t0);  // a 60 Hz display
        if (left > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(left));
        ++n;
    }
    const double work50 = cp.recorder()->capture_work().percentile_ns(0.5) / 1e3;
    const double work99 = cp.recorder()->capture_work().percentile_ns(0.99) / 1e3;
    cp.stop_recording();
    for (int i = 0; i < 2000 && cp.summaries().empty(); ++i) {  // the take closes on the drain thread
        app.frame();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    app.export_panel().wait();
    const capture::RecordingSummary s = cp.summaries().empty() ? capture::RecordingSummary{} : cp.summaries().back();
    const double p99 = pct(frame_ms, 0.99), l99 = pct(latency_ms, 0.99);
    std::printf("synthetic %4.0f Hz, %.0f s recorded while the UI scrubs and exports (%d UI frames at <= 60 Hz):\n",
                rate, seconds, n);
    std::printf("  %-42s %lld of %lld frames (goal 0: %s); curve samples skipped %lld\n", "dropped",
                static_cast<long long>(s.frames_dropped), static_cast<long long>(s.frames_from_source),
                s.frames_dropped == 0 ? "met" : "NOT met", static_cast<long long>(cp.figures().curve_skipped));
    std::printf("  %-42s p50 %6.2f ms  p99 %6.2f ms  max %6.2f ms  (goal p99 <= 16.7 ms: %s)\n", "UI frame time",
                pct(frame_ms, 0.5), p99, frame_ms.empty() ? 0.0 : *std::max_element(frame_ms.begin(), frame_ms.end()),
                p99 <= 16.7 ? "met" : "NOT met");
    const double goal = std::max(16.7, pct(frame_ms, 0.5)) + 5;
    std::printf("  %-42s p50 %6.2f ms  p99 %6.2f ms  (goal p99 <= one UI frame + 5 ms = %.1f ms: %s)\n",
                "source-to-screen latency", pct(latency_ms, 0.5), l99, goal, l99 <= goal ? "met" : "NOT met");
    std::printf("  %-42s p50 %6.2f us  p99 %6.2f us  (no readers: p50 %.2f us, p99 %.2f us)\n",
                "capture thread per frame, UI reading", work50, work99, bare50, bare99);
    std::printf("  %-42s %lld frames, %lld bytes: %s\n", "take", static_cast<long long>(s.frames_recorded),
                static_cast<long long>(s.bytes), s.path.c_str());
}

}  // namespace

int run_bench_editor_capture(int w, int h, double seconds, const std::vector<double>& rates) {
    const std::string dir = (std::filesystem::temp_directory_path() / "rosemotion-bench-capture").string();
    std::filesystem::create_directories(dir);
    std::printf("rosemotion bench editor --capture: %dx%d, headless host\n", w, h);
    for (double rate : rates) bench_rate(w, h, rate, seconds, dir);
    return 0;
}

}  // namespace rosemotion::editor
