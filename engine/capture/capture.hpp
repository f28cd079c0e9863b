// The capture thread: drives a FrameSource on its own named thread, applies
// the hand choice (docs/recording.md 6.2), tells the tracker state, publishes
// the newest frame for any number of lock-free readers (a seqlock), and hands
// fixed-size frame records to ONE consumer through a single-producer/single-
// consumer ring. The capture thread never waits for anybody: when the ring is
// full the frame is dropped and counted (except for sources that are not
// live, see CaptureOptions::block_when_full); readers of the newest frame and
// of the counters never block it (seqlock.hpp).
//
// Most users want a Recorder (recorder.hpp), which owns a Capture, drains its
// ring on a thread of its own and writes takes; Capture is the building block
// for code that needs every frame itself (tests, `devices`).
#pragma once

#include "capture/frame_source.hpp"
#include "capture/seqlock.hpp"
#include "formats/take/take_file.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

namespace rosemotion::capture {

/// A lock-free single-producer/single-consumer ring of fixed-size slots.
/// Capacity is a power of two; one thread produces, one consumes.
template <class T>
class SpscRing {
public:
    explicit SpscRing(std::size_t capacity_pow2) : slots_(new T[capacity_pow2]), mask_(capacity_pow2 - 1) {}
    std::size_t capacity() const { return mask_ + 1; }

    /// Fills the next free slot in place; false (nothing written) when full.
    template <class Fill>
    bool try_push(Fill&& fill) {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        if (head - tail_cache_ > mask_) {
            tail_cache_ = tail_.load(std::memory_order_acquire);
            if (head - tail_cache_ > mask_) return false;
        }
        fill(slots_[head & mask_]);
        head_.store(head + 1, std::memory_order_release);
        return true;
    }
    /// Copies the oldest record out; false when empty.
    bool try_pop(T& out) {
        const std::size_t tail = tail_.load(std::memory_order_relaxed);
        if (tail == head_cache_) {
            head_cache_ = head_.load(std::memory_order_acquire);
            if (tail == head_cache_) return false;
        }
        out = slots_[tail & mask_];
        tail_.store(tail + 1, std::memory_order_release);
        return true;
    }
    std::size_t size_approx() const {
        return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
    }

private:
    std::unique_ptr<T[]> slots_;
    const std::size_t mask_;
    alignas(64) std::atomic<std::size_t> head_{0};
    std::size_t tail_cache_ = 0;  // producer's view of tail
    alignas(64) std::atomic<std::size_t> tail_{0};
    std::size_t head_cache_ = 0;  // consumer's view of head
};

/// One frame as it travels through the ring and as readers see it: the
/// take file's records plus where it came from. Trivially copyable.
struct CaptureRecord {
    std::int64_t produced_ns = 0;           ///< steady clock (CLOCK_MONOTONIC) when the source delivered it, ns
    std::int64_t source_index = 0;          ///< 1-based: this is the n-th frame the source delivered
    std::int64_t drops_before = 0;          ///< frames dropped (ring full) before this one was queued
    std::int64_t hands_dropped_before = 0;  ///< hands beyond kTakeMaxHands before this frame
    TakeFrameRecord header{};
    TakeHandRecord hands[kTakeMaxHands];
    /// Bytes up to and including the last used hand (what a copy needs).
    std::size_t used_bytes() const;
};

enum class HandChoice { Right, Left, Both };
const char* to_string(HandChoice c);

/// docs/recording.md 6.4, improved: which state the tracker is in for the chosen hand.
enum class TrackerState { Waiting, NoHand, RightHandOnly, LeftHandOnly, NoFingers, Tracking };
const char* to_string(TrackerState s);
TrackerState tracker_state(const Frame& frame, HandChoice choice);

/// Where the capture thread is. Opening: start() was called, the source's
/// open() runs on the capture thread. Streaming: open() returned, poll()
/// runs. Stopped: the thread ended (stop asked, source ended, frame count);
/// Failed: it ended because open() or poll() threw.
enum class CaptureState { NotStarted, Opening, Streaming, Stopped, Failed };
const char* to_string(CaptureState s);

/// What the capture thread tells its consumer, in order, through the event
/// ring (docs/recording.md 6.5).
enum class CaptureEventKind {
    Opening,  ///< the capture thread is opening the source (text: the source's name)
    Open,     ///< open() returned (text: the device description)
    Device,   ///< the device description changed (text: the new one)
    Tracker,  ///< the tracker state changed (text: "tracker: right hand only"...; `tracker` set)
    Source,   ///< a message of the source (connection made or lost, loop...; `error` if it is a problem)
    Error,    ///< open() or poll() threw (text: the message; `bad_input` for an InputError)
    Stopped,  ///< the thread ended (text: the stop reason); always the last event
};
const char* to_string(CaptureEventKind k);

struct CaptureEvent {
    CaptureEventKind kind = CaptureEventKind::Source;
    std::int64_t host_time_us = 0;  ///< host wall clock (Unix epoch)
    bool error = false;
    bool bad_input = false;  ///< Error only: the source's input was bad (InputError: exit status 2)
    TrackerState tracker = TrackerState::Waiting;  ///< Tracker only
    char text[240] = {};
};

struct CaptureOptions {
    HandChoice hand = HandChoice::Both;  ///< hands of other types are removed from each frame (docs/recording.md 6.2)
    std::int64_t max_frames = 0;         ///< stop after this many frames from the source (0: no limit)
    std::size_t ring_capacity = 4096;    ///< records; a power of two
    int poll_timeout_ms = 50;            ///< how long one poll() may wait (bounds the reaction to a stop)
    /// For sources that are not live (as-fast-as-possible synthetic or
    /// replay): wait for ring space instead of dropping. Never for devices.
    bool block_when_full = false;
    const char* thread_name = "rm-capture";
};

/// Counters of the capture thread. Each is exact and only grows; they are
/// read one by one, so a snapshot taken while frames arrive may mix counts
/// of consecutive frames (the CaptureRecord of a frame carries its own
/// consistent counts). Invariant once stopped: frames_from_source ==
/// frames_queued + frames_dropped.
struct CaptureStats {
    CaptureState state = CaptureState::NotStarted;
    TrackerState tracker = TrackerState::Waiting;
    std::int64_t frames_from_source = 0;  ///< frames the source delivered (every one is published to readers)
    std::int64_t frames_queued = 0;       ///< of those, put into the ring for the consumer
    std::int64_t frames_dropped = 0;      ///< of those, not put into the ring because it was full
    std::int64_t hands_dropped = 0;       ///< hands beyond kTakeMaxHands in a frame (not in its record)
    std::int64_t events_dropped = 0;      ///< events lost because the event ring was full
    double rate_hz = 0;                   ///< the source's frame rate by its timestamps over the last ~0.5 s
    bool finished = false;                ///< the thread has ended
    bool failed = false;                  ///< it ended because the source threw
    std::string stop_reason;              ///< once finished: "source ended", "frame count reached", the reason
                                          ///< given to request_stop(), or "source failed: ..."
};

/// Threading contract:
/// - start(), request_stop(), join() and the destructor: the owning thread
///   (request_stop() may also be called from any other thread);
/// - pop() and pop_event(): one consumer thread at a time;
/// - latest(), latest_sequence(), stats(), device(), timings: any thread,
///   any number, lock-free; they never delay the capture thread.
/// The source itself is touched only by the capture thread after start().
class Capture {
public:
    Capture(std::unique_ptr<FrameSource> source, CaptureOptions options);
    ~Capture();  ///< stops and joins
    Capture(const Capture&) = delete;
    Capture& operator=(const Capture&) = delete;

    /// Starts the capture thread and returns at once. The thread opens the
    /// source; success or failure arrives as an Open or Error event (then
    /// Stopped) and in stats().state. Call once.
    void start();
    /// Asks the thread to stop after the current poll (returns at once). The
    /// first reason given is the stop reason, unless the thread had already
    /// ended by itself.
    void request_stop(const std::string& reason = "stopped");
    void join();

    /// Consumer side (one thread): the oldest queued record / event.
    bool pop(CaptureRecord& out) { return frames_.try_pop(out); }
    bool pop_event(CaptureEvent& out) { return events_.try_pop(out); }
    std::size_t pending() const { return frames_.size_approx(); }

    /// Any thread: the newest frame from the source (after the hand choice),
    /// whether or not it found room in the ring. False before the first one.
    bool latest(CaptureRecord& out) const { return latest_.load(out); }
    /// Any thread: changes whenever a new frame is published (cheap poll).
    std::uint64_t latest_sequence() const { return latest_.sequence(); }
    CaptureStats stats() const;
    /// The source's device description as of the last change (lock-free copy).
    std::string device() const;
    /// Steady-clock time (ns) up to which every frame the source delivered
    /// has been queued or dropped: a consumer that has seen progress_ns() >= t
    /// and then emptied the ring has every frame produced before t.
    std::int64_t progress_ns() const { return progress_ns_.load(std::memory_order_acquire); }
    /// Capture-thread time per frame, ns: from poll() returning a frame to the
    /// frame being published and queued (the hand choice, the tracker state,
    /// encoding, the seqlock store, the ring push; not the wait for the frame).
    const DurationHistogram& work_per_frame() const { return work_ns_; }

private:
    struct Text {
        char text[256];
    };
    void thread_main();
    void run_source();
    void push_event(CaptureEventKind kind, const std::string& text, bool error = false, bool bad_input = false);
    void publish_device();
    void finish(const std::string& own_reason, bool failed);

    std::unique_ptr<FrameSource> source_;
    CaptureOptions options_;
    SpscRing<CaptureRecord> frames_;
    SpscRing<CaptureEvent> events_;
    std::thread thread_;
    // 0 running, 1 stop claimed by a requester, 2 stop requested (reason set), 3 ended by itself.
    std::atomic<int> stop_state_{0};
    char requested_reason_[256] = {};  // written once by the requester that claimed state 1, read after 2
    char own_reason_[256] = {};        // written by the capture thread before finished_ is set
    std::atomic<std::int64_t> from_source_{0}, queued_{0}, dropped_{0}, hands_dropped_{0}, events_dropped_{0};
    std::atomic<std::int64_t> progress_ns_{0};
    std::atomic<double> rate_hz_{0};
    std::atomic<int> state_{0}, tracker_{0};
    std::atomic<bool> finished_{false}, failed_{false};
    Seqlock<CaptureRecord> latest_;
    Seqlock<Text> device_;
    DurationHistogram work_ns_;
    CaptureRecord scratch_;  // the capture thread's encoding buffer
};

/// Steady-clock now in ns, and the host wall clock in us (Frame::host_time_us).
std::int64_t steady_ns();

}  // namespace rosemotion::capture
