// The capture panel (issue 12): a live source inside the editor, its device
// status, a live view of the newest frame, takes recorded while the UI keeps
// drawing, and joint-angle curves that scroll during capture.
//
//   source --> Recorder (capture thread, ring, drain thread, take writer; capture/recorder.hpp)
//                 |  latest(): the live view (lock-free seqlock read, once per UI frame)
//                 |  on_frame (drain thread): a copy into a lock-free ring for the curves
//                 v
//   UI thread: events (tracker state, source messages, takes started/stopped),
//              the curve ring -> TrackCache::push -> the new rows solved (solve/solver.hpp)
//
// Nothing here can make the recorder drop a frame: the UI only reads the
// seqlock and pops its own ring; when the UI is slow (a modal dialog, an
// export) that ring fills and curve samples are skipped (and counted), never
// the take's frames (docs/recording.md 9). All calls are on the UI thread.
#pragma once

#include "editor/angle_model.hpp"
#include "editor/editor_app.hpp"

#include "capture/recorder.hpp"
#include "capture/sources.hpp"
#include "capture/usb.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"
#include "solve/track_cache.hpp"

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rosemotion::editor {

class TextureTarget;

enum class CaptureSourceKind { Synthetic, Replay, LeapC, WebSocket };

/// What the panel's form holds (the spec given to capture::make_source).
struct CaptureForm {
    CaptureSourceKind kind = CaptureSourceKind::Synthetic;
    std::string motion = "mix";  ///< synthetic motion (capture/synthetic.hpp names)
    double rate_hz = 120;        ///< synthetic rate
    capture::HandChoice synthetic_hand = capture::HandChoice::Right;
    std::string replay_file;  ///< replay: a recording or take
    double speed = 1;
    bool loop = true;
    std::string leapc_library;  ///< empty: the usual places (capture/leapc.hpp)
    std::string ws_url = "ws://127.0.0.1:6437/v6.json";
    capture::HandChoice hand = capture::HandChoice::Both;  ///< hands recorded (docs/recording.md 6.2)
    double fps_limit = 0;  ///< frame-rate setting (docs/recording.md 6.3); 0: every frame
    /// Live curves: reference, hand and how many seconds scroll by.
    ReferenceMode reference = ReferenceMode::FirstFrame;
    HandType curve_hand = HandType::Right;
    double window_s = 5;
    std::int64_t max_frames = 0;   ///< stop the source after this many frames (0: no limit)
    std::vector<CurveKey> curves;  ///< (node, axis) shown; default: index 2 X, wrist X
};

/// The spec string capture::make_source takes for a form ("synthetic:mix", "replay:F", "leapc", "ws://...").
std::string source_spec(const CaptureForm& form);

/// "12.3 kB" / "4.56 MB"; "1:02.50" (minutes:seconds) for the panel's take row.
std::string bytes_text(std::int64_t bytes);
std::string elapsed_text(double seconds);

/// A dated take name in `folder`: take-YYYYMMDD-HHMMSS.take (UTC), with -2, -3 ... when it exists.
std::string dated_take_path(const std::string& folder);

/// The device verdict and what to do about it (as `rosemotion devices` says it).
struct DeviceStatus {
    capture::UsbScan usb;
    bool leapc_found = false;
    std::string leapc_path, leapc_error;
    int scans = 0;                  ///< scans so far (hotplug events trigger one)
    std::vector<std::string> plug;  ///< "plugged in: ...", "unplugged: ..." (newest last, at most 8)
};

/// What the panel measured while live (the bench and the tests read it).
struct LiveFigures {
    double rate_hz = 0;                    ///< the source's frame rate (its timestamps)
    std::int64_t frames = 0, dropped = 0;  ///< from the source / lost in the ring (all takes)
    std::int64_t curve_skipped = 0;        ///< curve samples skipped because the UI was slow (never take frames)
    double latency_ms = 0;                 ///< source delivered -> shown by the UI (last UI frame)
    std::uint64_t shown_sequence = 0;      ///< the seqlock sequence of the frame shown
    std::int64_t shown_produced_ns = 0;    ///< when the source delivered the frame shown (steady clock)
};

class CapturePanel {
public:
    CapturePanel();
    ~CapturePanel();
    CapturePanel(const CapturePanel&) = delete;
    CapturePanel& operator=(const CapturePanel&) = delete;

    CaptureForm form;
    /// The folder of dated takes (kept in the settings); empty: config_dir()/takes.
    std::string folder;
    /// The next take's file (the panel's field; empty: a dated name in `folder`).
    std::string out_path;

    /// Starts the chosen source (non-blocking: it opens on the capture
    /// thread). False with error() when the spec is bad. Stops a running one
    /// first. `record`: a take begins with the source's very first frame (R
    /// while no source runs).
    bool start_live(bool record = false);
    /// Stops the source; an open take closes complete ("stopped").
    void stop_live();
    bool live() const { return recorder_ != nullptr; }
    /// Starts a take to out_path (or a dated name); false with error() when not live.
    bool start_recording();
    void stop_recording();
    /// R: starts the source when needed and a take, or stops the take.
    void toggle_recording();
    bool recording() const;
    /// The take being written or the last one (empty before the first).
    const std::string& take_path() const { return take_path_; }

    /// Once per UI frame before drawing: events, curve samples, status.
    void update();
    /// A take that ended since the last call ("" if none): the editor opens it.
    std::string take_finished();
    /// Every recording that ended (recorder summaries, this live session and earlier ones).
    const std::vector<capture::RecordingSummary>& summaries() const { return summaries_; }
    /// The panel's messages (events, newest last, at most 200).
    const std::deque<std::string>& log() const { return log_; }
    const std::string& error() const { return error_; }
    std::string tracker_text() const;
    LiveFigures figures() const { return figures_; }
    capture::RecorderStats stats() const;
    capture::Recorder* recorder() { return recorder_.get(); }
    /// The live curve samples: time (s, device clock from the curve anchor) and values per form.curves.
    const std::vector<double>& curve_times() const { return curve_t_; }
    const std::vector<std::vector<double>>& curve_values() const { return curve_v_; }
    /// Other live curves (the panel's Joints... picker): the rows the cache
    /// holds from the last two windows are solved again on the next frame.
    void set_curves(std::vector<CurveKey> curves) {
        form.curves = std::move(curves);
        resolve_curves();
    }
    /// The device timestamp (us) of the curves' first frame (the reference's
    /// first frame), -1 before it arrived.
    std::int64_t curve_anchor_timestamp_us() const {
        return anchor_row_ < 0 ? -1 : cache_->timestamp_us(cache_->source_frame(form.curve_hand, anchor_row_));
    }
    /// Source-to-screen latency of every live-view draw so far (ms; the bench's p99).
    const std::vector<double>& latency_samples() const { return latency_ms_; }
    DeviceStatus device_status() const;

    /// Draws the panel's content into the current ImGui window (the side panel).
    void draw(const std::string& config_folder);
    /// The live view: the newest frame drawn into `w` x `h` at the cursor,
    /// framed on the hand once (from `camera`'s angles), then orbited (left
    /// drag), panned (middle or shift drag) and zoomed (wheel) as the
    /// viewport is; reframe() frames the hand again (F).
    void draw_live_view(render::Renderer& renderer, const render::Camera& camera, float w, float h);
    void reframe() { framed_ = false; }
    /// The live view's camera (valid once framed()).
    const render::Camera& live_camera() const { return live_camera_; }
    bool framed() const { return framed_; }
    /// The Record button's rectangle in the last frame (tests click it).
    const LayoutRects::Rect& record_button() const { return record_rect_; }

private:
    void handle_events();
    void reset_curves(std::int64_t from_ns);
    void resolve_curves();
    void drain_curves();
    void solve_new_rows();
    void draw_source_form();
    void draw_status();
    void draw_record_row(const std::string& config_folder);
    void draw_curves_plot();
    void draw_live_line();
    void start_device_watch();
    void add_log(const std::string& s);

    std::unique_ptr<capture::Recorder> recorder_;
    std::string spec_;
    std::uint64_t event_cursor_ = 0;
    std::string error_, take_path_, finished_;
    std::deque<std::string> log_;
    std::vector<capture::RecordingSummary> summaries_;
    capture::TrackerState tracker_ = capture::TrackerState::Waiting;
    bool service_reachable_ = false;
    LiveFigures figures_;
    // The drain thread's copies for the curves (on_frame pushes, the UI pops).
    std::shared_ptr<capture::SpscRing<capture::CaptureRecord>> curve_ring_holder_;
    std::shared_ptr<std::atomic<std::int64_t>> curve_skipped_;
    std::int64_t curves_from_ns_ = 0;  // frames produced before this are not in the curves
    bool pending_take_ = false;        // start_recording() asked, RecordingStarted/Failed not seen yet
    std::vector<double> latency_ms_;
    std::shared_ptr<TrackCache> cache_;
    int solved_rows_ = 0, anchor_row_ = -1;
    std::vector<double> curve_t_;
    std::vector<std::vector<double>> curve_v_;
    // Device watch (its own thread: USB scans never wait in the UI).
    struct Watch;
    std::unique_ptr<Watch> watch_;
    // Live view.
    std::unique_ptr<TextureTarget> target_;
    render::Camera live_camera_;
    bool framed_ = false;
    double hover_since_ = -1;  // ImGui time the live view was first hovered (its tooltip)
    void frame_live_camera(const render::Scene& scene, const render::Camera& camera);
    LayoutRects::Rect record_rect_;
    float window_f_ = 5;
    char folder_buf_[1024] = "", path_buf_[1024] = "", replay_buf_[1024] = "", leapc_buf_[1024] = "", ws_buf_[512] = "";
};

}  // namespace rosemotion::editor
