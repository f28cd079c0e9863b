// The recorder: a live source with a live view, and takes recorded from it
// while it keeps streaming (docs/recording.md 9).
//
//   source --poll--> capture thread --seqlock--> any number of readers (latest frame, stats)
//                          |
//                          +--SPSC ring--> drain thread --> TakeWriter (own writer thread) --> X.take
//                                               |
//                                               +--> event history (readers drain it with a cursor)
//
// A Recorder owns the capture thread (capture.hpp), the ring, a drain thread
// and the take writer of the current recording. Starting is non-blocking:
// the source opens on the capture thread and says so with events. A
// recording is started and stopped by commands that the drain thread carries
// out; frames are recorded by their production time: a take holds exactly
// the frames the source delivered between start_recording() and
// stop_recording() (after the hand choice and the frame-rate setting,
// docs/recording.md 6), and closes complete (end chunk, synced) while the
// live view goes on.
//
// Threading contract:
// - The owner thread (the UI, the CLI) calls start(), start_recording(),
//   stop_recording(), stop(), join() and the destructor. The commands return
//   at once (no file is opened or closed on the caller's thread); their
//   outcome arrives as events. They may also be called from several threads
//   (a short mutex the capture thread never takes).
// - Readers: latest(), latest_sequence(), stats(), device(), timings():
//   any thread, any number, lock-free; the capture thread never waits for a
//   reader (seqlock.hpp). events_since(): any thread, a mutex shared with the
//   drain thread only.
// - on_frame (RecorderOptions) runs on the drain thread for every queued
//   frame, in order: it must be quick (a slow callback fills the ring and
//   frames are dropped, and counted) and must not call the recorder's
//   commands or join().
// - The source is used by the capture thread only.
#pragma once

#include "capture/capture.hpp"
#include "formats/take/take_file.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace rosemotion::capture {

struct RecorderOptions {
    HandChoice hand = HandChoice::Both;  ///< hands kept in frames (live view and takes), docs/recording.md 6.2
    double fps = 0;                      ///< frame-rate setting of takes (docs/recording.md 6.3); 0: every frame
    std::size_t ring_capacity = 4096;    ///< capture -> drain ring, records (a power of two)
    int poll_timeout_ms = 50;
    bool block_when_full = false;      ///< sources that are not live only (see CaptureOptions)
    std::int64_t max_frames = 0;       ///< stop the source after this many frames (0: no limit)
    int drain_period_us = 100;         ///< how long the drain thread sleeps when the ring is empty
    std::size_t event_history = 4096;  ///< events kept for events_since()
    /// Called on the drain thread with every queued frame, in order (see the
    /// threading contract above). Optional.
    std::function<void(const CaptureRecord&)> on_frame;
};

struct RecordingRequest {
    std::string path;  ///< the take to write
    /// Metadata of the take. The recorder fills source, device, hand,
    /// fps_setting, nominal_rate_hz, the start time, host and writer
    /// ("rosemotion VERSION") where they are empty/0.
    TakeMetadata metadata;
    TakeWriterOptions writer;     ///< overwrite, flush and sync periods
    std::int64_t max_frames = 0;  ///< stop the recording after this many recorded frames (0: no limit)
    double max_take_time_s = 0;   ///< stop it when a frame is more than this after the first (device clock)
    /// At max_frames / max_take_time_s, stop the source too (with the same
    /// reason) and close the take only when the source has stopped, so that
    /// the source's last events are in it (the CLI's one-take recording).
    bool stop_source_at_limit = false;
};

/// A recording that ended (or failed to start).
struct RecordingSummary {
    std::uint64_t number = 0;  ///< 1, 2, ... in the order of start_recording()
    std::string path;
    bool started = false;              ///< the take file was created
    std::string error;                 ///< why it did not start, or a write error at the end
    std::string stop_reason;           ///< "stopped", "frame count reached", "duration reached", "source ended"...
    std::int64_t frames_recorded = 0;  ///< frames in the take (== its end chunk's frames_recorded)
    /// Frames the source delivered from the take's first to its last frame
    /// (those the frame-rate setting skipped and those dropped included).
    std::int64_t frames_from_source = 0;
    std::int64_t frames_dropped = 0;                             ///< frames lost in the ring while the take was open
    std::int64_t hands_dropped = 0;                              ///< hands beyond 4 per frame while the take was open
    std::int64_t first_timestamp_us = 0, last_timestamp_us = 0;  ///< device clock of the first and last frame
    std::int64_t bytes = 0;                                      ///< size of the closed take file
};

enum class RecorderEventKind {
    Opening,
    Open,
    Device,
    Tracker,
    Source,
    Error,
    Stopped,           ///< from the capture thread (CaptureEventKind)
    RecordingStarted,  ///< the take file was created (text: its path)
    RecordingFailed,   ///< it could not be (text: why); `recording` says which
    RecordingStopped,  ///< the take is closed and complete (text: the stop reason); see last_recording()
};
const char* to_string(RecorderEventKind k);

struct RecorderEvent {
    std::uint64_t sequence = 0;  ///< 1, 2, ... (for events_since)
    RecorderEventKind kind = RecorderEventKind::Source;
    std::int64_t host_time_us = 0;
    bool error = false;
    bool bad_input = false;  ///< Error: InputError of the source (exit status 2 in the CLI)
    TrackerState tracker = TrackerState::Waiting;
    std::uint64_t recording = 0;  ///< Recording* events: the recording's number
    std::string text;
};

/// What a reader sees at once (each part exact; see CaptureStats for how
/// the capture counters are read).
struct RecorderStats {
    CaptureStats capture;                ///< source state, tracker, frames from source / queued / dropped, rate
    bool recording = false;              ///< a take is open now
    std::uint64_t recording_number = 0;  ///< the open (or last) recording
    std::int64_t take_frames = 0;        ///< frames in the open (or last) take
    double take_time_s = 0;              ///< its device-clock span (last - first frame)
    std::int64_t take_bytes = 0;         ///< bytes written to it so far
    std::int64_t take_dropped = 0;       ///< frames dropped while it was open
    std::int64_t frames_recorded = 0;    ///< frames in every take so far
    std::int64_t frames_drained = 0;     ///< frames the drain thread took from the ring
    bool finished = false;               ///< capture ended, ring drained, takes closed: join() returns at once
};

class Recorder {
public:
    Recorder(std::unique_ptr<FrameSource> source, RecorderOptions options);
    /// Stops the source, closes an open take (stop reason "stopped") and joins.
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    /// Starts the capture thread (which opens the source) and the drain
    /// thread; returns at once. Call once.
    void start();
    /// Asks for a take; returns its number at once. Called before start(),
    /// the take begins with the source's first frame; afterwards, with the
    /// first frame produced after this call. The file is created by the
    /// drain thread once the source is open (RecordingStarted or
    /// RecordingFailed). One recording at a time: a second request while one
    /// is open or pending fails (RecordingFailed).
    std::uint64_t start_recording(RecordingRequest request);
    /// Ends the open recording with the last frame produced before this call;
    /// the drain thread closes the take (RecordingStopped). No-op without one.
    void stop_recording(const std::string& reason = "stopped");
    /// Stops the source (the open take ends with the source's last frame and
    /// `reason`); returns at once.
    void stop(const std::string& reason = "stopped");
    /// Waits until the capture and drain threads ended (after stop(), or a
    /// source that ended or failed).
    void join();

    // ---- readers (any thread) ----
    bool latest(CaptureRecord& out) const { return capture_.latest(out); }
    std::uint64_t latest_sequence() const { return capture_.latest_sequence(); }
    RecorderStats stats() const;
    std::string device() const { return capture_.device(); }
    /// Capture-thread time per frame (Capture::work_per_frame) and the ring
    /// latency (produced -> taken by the drain thread), ns.
    const DurationHistogram& capture_work() const { return capture_.work_per_frame(); }
    const DurationHistogram& ring_latency() const { return ring_latency_; }
    /// Events with sequence >= cursor, oldest first; cursor is set past the
    /// last one returned. Start with cursor = 0 (or 1). If the history
    /// (RecorderOptions::event_history) no longer holds some, `missed` says
    /// how many.
    std::vector<RecorderEvent> events_since(std::uint64_t& cursor, std::uint64_t* missed = nullptr) const;
    /// The last recording that ended or failed.
    std::optional<RecordingSummary> last_recording() const;
    /// Every recording that ended or failed, in order.
    std::vector<RecordingSummary> recordings() const;

    /// As given at construction (immutable).
    const std::string& source_name() const { return source_name_; }
    double nominal_rate_hz() const { return nominal_rate_hz_; }

private:
    struct Command {
        enum class Kind { Start, Stop } kind;
        std::uint64_t number = 0;
        std::int64_t at_ns = 0;  // steady clock of the call (0: before start: from the first frame)
        RecordingRequest request;
        std::string reason;
    };
    struct Take;         // the open recording (recorder.cpp)
    struct DrainStats {  // published by the drain thread (seqlock)
        bool recording;
        std::uint64_t recording_number;
        std::int64_t take_frames, take_first_ts, take_last_ts, take_bytes, take_dropped, frames_recorded,
            frames_drained;
        bool finished;
    };

    void drain_main();
    void handle_commands();
    void handle_capture_event(const CaptureEvent& e);
    void handle_frame(const CaptureRecord& r);
    void open_take();
    void limit_reached(const std::string& reason, const CaptureRecord& r);
    void close_take(std::string reason, std::int64_t drops_now, std::int64_t hands_dropped_now);
    void fail_pending(const std::string& why);
    void add_event(RecorderEvent e);
    void publish_stats(bool finished = false);
    void finish_recording(RecordingSummary s);

    RecorderOptions options_;
    std::string source_name_;
    double nominal_rate_hz_ = 0;
    Capture capture_;
    std::thread drain_;
    std::atomic<bool> started_{false};

    // Commands (owner threads -> drain thread).
    std::mutex command_mutex_;
    std::vector<Command> commands_;
    std::atomic<bool> commands_pending_{false};
    std::uint64_t next_number_ = 1;  // under command_mutex_
    bool drain_done_ = false;        // under command_mutex_

    // Drain thread state.
    std::unique_ptr<Take> take_;
    std::optional<Command> pending_start_;
    std::optional<Command> pending_stop_;
    std::int64_t frames_recorded_ = 0, frames_drained_ = 0;
    DurationHistogram ring_latency_;
    Seqlock<DrainStats> drain_stats_;

    // Events and summaries (drain thread -> readers).
    mutable std::mutex event_mutex_;
    std::deque<RecorderEvent> events_;
    std::uint64_t next_event_ = 1;
    std::vector<RecordingSummary> summaries_;
};

}  // namespace rosemotion::capture
