// The capture thread (capture.hpp).
#include "capture/capture.hpp"

#include "util/error.hpp"

#include <pthread.h>
#include <time.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>

namespace rosemotion::capture {

std::int64_t steady_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

const char* to_string(HandChoice c) {
    switch (c) {
        case HandChoice::Right:
            return "right";
        case HandChoice::Left:
            return "left";
        case HandChoice::Both:
            return "both";
    }
    return "?";
}

const char* to_string(TrackerState s) {
    switch (s) {
        case TrackerState::Waiting:
            return "waiting for frames";
        case TrackerState::NoHand:
            return "no hand";
        case TrackerState::RightHandOnly:
            return "right hand only";
        case TrackerState::LeftHandOnly:
            return "left hand only";
        case TrackerState::NoFingers:
            return "no fingers";
        case TrackerState::Tracking:
            return "tracking";
    }
    return "?";
}

TrackerState tracker_state(const Frame& frame, HandChoice choice) {
    if (frame.hands.empty()) return TrackerState::NoHand;
    bool wanted = false, wanted_with_fingers = false;
    for (const Hand& h : frame.hands) {
        bool match = choice == HandChoice::Both || (choice == HandChoice::Right) == (h.type == HandType::Right);
        if (!match) continue;
        wanted = true;
        wanted_with_fingers = wanted_with_fingers || h.has_fingers;
    }
    if (wanted_with_fingers) return TrackerState::Tracking;
    if (wanted) return TrackerState::NoFingers;
    return choice == HandChoice::Right ? TrackerState::LeftHandOnly : TrackerState::RightHandOnly;
}

const char* to_string(CaptureState s) {
    switch (s) {
        case CaptureState::NotStarted:
            return "not started";
        case CaptureState::Opening:
            return "opening";
        case CaptureState::Streaming:
            return "streaming";
        case CaptureState::Stopped:
            return "stopped";
        case CaptureState::Failed:
            return "failed";
    }
    return "?";
}

const char* to_string(CaptureEventKind k) {
    switch (k) {
        case CaptureEventKind::Opening:
            return "opening";
        case CaptureEventKind::Open:
            return "open";
        case CaptureEventKind::Device:
            return "device";
        case CaptureEventKind::Tracker:
            return "tracker";
        case CaptureEventKind::Source:
            return "source";
        case CaptureEventKind::Error:
            return "error";
        case CaptureEventKind::Stopped:
            return "stopped";
    }
    return "?";
}

std::size_t CaptureRecord::used_bytes() const {
    const int n = std::clamp<int>(header.hand_count, 0, kTakeMaxHands);
    return offsetof(CaptureRecord, hands) + sizeof(TakeHandRecord) * static_cast<std::size_t>(n);
}

namespace {
void copy_text(char* dst, std::size_t cap, const std::string& text) {
    const std::size_t n = std::min(text.size(), cap - 1);
    std::memcpy(dst, text.data(), n);
    dst[n] = 0;
}
}  // namespace

Capture::Capture(std::unique_ptr<FrameSource> source, CaptureOptions options)
    : source_(std::move(source)), options_(options), frames_(options.ring_capacity), events_(256) {
    if (options.ring_capacity == 0 || (options.ring_capacity & (options.ring_capacity - 1)) != 0)
        throw std::invalid_argument("capture ring capacity must be a power of two");
    if (!source_) throw std::invalid_argument("capture without a source");
}

Capture::~Capture() {
    request_stop();
    join();
}

void Capture::start() {
    if (thread_.joinable() || state_.load() != static_cast<int>(CaptureState::NotStarted))
        throw std::logic_error("Capture::start called twice");
    state_.store(static_cast<int>(CaptureState::Opening), std::memory_order_release);
    thread_ = std::thread([this] { thread_main(); });
}

void Capture::request_stop(const std::string& reason) {
    int expected = 0;
    if (!stop_state_.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) return;
    copy_text(requested_reason_, sizeof requested_reason_, reason);
    stop_state_.store(2, std::memory_order_release);
}

void Capture::join() {
    if (thread_.joinable()) thread_.join();
}

std::string Capture::device() const {
    Text t{};
    if (!device_.load(t)) return {};
    t.text[sizeof t.text - 1] = 0;
    return t.text;
}

CaptureStats Capture::stats() const {
    CaptureStats s;
    s.state = static_cast<CaptureState>(state_.load(std::memory_order_acquire));
    s.tracker = static_cast<TrackerState>(tracker_.load(std::memory_order_relaxed));
    s.frames_from_source = from_source_.load(std::memory_order_relaxed);
    s.frames_queued = queued_.load(std::memory_order_relaxed);
    s.frames_dropped = dropped_.load(std::memory_order_relaxed);
    s.hands_dropped = hands_dropped_.load(std::memory_order_relaxed);
    s.events_dropped = events_dropped_.load(std::memory_order_relaxed);
    s.rate_hz = rate_hz_.load(std::memory_order_relaxed);
    s.finished = finished_.load(std::memory_order_acquire);
    if (s.finished) {
        s.failed = failed_.load(std::memory_order_relaxed);
        int st = stop_state_.load(std::memory_order_acquire);
        while (st == 1) {  // a requester is writing its reason (a few instructions)
            std::this_thread::yield();
            st = stop_state_.load(std::memory_order_acquire);
        }
        s.stop_reason = st == 2 && !s.failed ? requested_reason_ : own_reason_;
    }
    return s;
}

void Capture::push_event(CaptureEventKind kind, const std::string& text, bool error, bool bad_input) {
    bool ok = events_.try_push([&](CaptureEvent& e) {
        e.kind = kind;
        e.host_time_us = unix_time_us();
        e.error = error;
        e.bad_input = bad_input;
        e.tracker = static_cast<TrackerState>(tracker_.load(std::memory_order_relaxed));
        copy_text(e.text, sizeof e.text, text);
    });
    if (!ok) events_dropped_.store(events_dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

void Capture::publish_device() {
    Text t{};
    copy_text(t.text, sizeof t.text, source_->device());
    device_.store(t);
}

void Capture::finish(const std::string& own_reason, bool failed) {
    copy_text(own_reason_, sizeof own_reason_, own_reason);
    int st = 0;
    if (!stop_state_.compare_exchange_strong(st, 3, std::memory_order_acq_rel)) {
        while (st == 1) {  // a requester is writing its reason (a few instructions)
            std::this_thread::yield();
            st = stop_state_.load(std::memory_order_acquire);
        }
    }
    failed_.store(failed, std::memory_order_relaxed);
    // The Stopped event comes before `finished`: a consumer that saw
    // finished and then emptied the rings has every event.
    push_event(CaptureEventKind::Stopped, st == 2 && !failed ? requested_reason_ : own_reason_, failed);
    state_.store(static_cast<int>(failed ? CaptureState::Failed : CaptureState::Stopped), std::memory_order_release);
    finished_.store(true, std::memory_order_release);
}

void Capture::thread_main() {
    pthread_setname_np(pthread_self(), options_.thread_name);
    push_event(CaptureEventKind::Opening, source_->name());
    try {
        source_->open();
    } catch (const InputError& e) {
        for (auto& ev : source_->take_events()) push_event(CaptureEventKind::Source, ev.text, ev.error);
        push_event(CaptureEventKind::Error, e.what(), true, true);
        finish(std::string("source failed: ") + e.what(), true);
        return;
    } catch (const std::exception& e) {
        for (auto& ev : source_->take_events()) push_event(CaptureEventKind::Source, ev.text, ev.error);
        push_event(CaptureEventKind::Error, e.what(), true, false);
        finish(std::string("source failed: ") + e.what(), true);
        return;
    }
    publish_device();
    progress_ns_.store(steady_ns(), std::memory_order_release);
    state_.store(static_cast<int>(CaptureState::Streaming), std::memory_order_release);
    push_event(CaptureEventKind::Open, source_->device());
    for (auto& ev : source_->take_events()) push_event(CaptureEventKind::Source, ev.text, ev.error);
    run_source();
}

// (Over 100 lines: one loop whose per-frame steps share the loop state;
// keeping it whole keeps the capture thread's hot path readable in one place.)
// The poll loop; every frame is published to the readers and queued for the
// consumer (or dropped when the ring is full).
void Capture::run_source() {
    std::string last_device = source_->device();
    TrackerState state = TrackerState::Waiting;
    Frame frame;
    std::string reason;
    bool failed = false;
    // The rate is the source's own: frames per second of its timestamps over
    // the frames of the last ~0.5 s of wall time. A thread that was held up
    // and then catches up delivers a burst, but its frames still carry their
    // source times, so the figure stays the device's rate. A source whose
    // timestamps do not advance falls back to the arrival rate.
    std::int64_t window_start = steady_ns(), window_frames = 0;
    std::int64_t anchor_us = 0, last_us = 0;  // source time before the window, of its last frame
    bool anchored = false;
    auto update_rate = [&](std::int64_t now) {
        if (now - window_start < 500000000) return;
        double rate = 0;
        if (window_frames > 0 && anchored && last_us > anchor_us)
            rate = static_cast<double>(window_frames) * 1e6 / static_cast<double>(last_us - anchor_us);
        else if (window_frames > 0)
            rate = static_cast<double>(window_frames) * 1e9 / static_cast<double>(now - window_start);
        rate_hz_.store(rate, std::memory_order_relaxed);
        window_start = now;
        window_frames = 0;
        anchor_us = last_us;
    };
    auto bump = [](std::atomic<std::int64_t>& c, std::int64_t by = 1) {
        c.store(c.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);  // single writer
    };
    while (stop_state_.load(std::memory_order_relaxed) == 0) {
        PollStatus st;
        try {
            st = source_->poll(frame, options_.poll_timeout_ms);
        } catch (const InputError& e) {
            push_event(CaptureEventKind::Error, e.what(), true, true);
            reason = std::string("source failed: ") + e.what();
            failed = true;
            break;
        } catch (const std::exception& e) {
            push_event(CaptureEventKind::Error, e.what(), true, false);
            reason = std::string("source failed: ") + e.what();
            failed = true;
            break;
        }
        const std::int64_t produced = steady_ns();
        auto events = source_->take_events();
        if (!events.empty()) {
            for (auto& e : events) push_event(CaptureEventKind::Source, e.text, e.error);
            std::string dev = source_->device();
            if (dev != last_device) {
                last_device = dev;
                publish_device();
                push_event(CaptureEventKind::Device, dev);
            }
        }
        if (st == PollStatus::Ended) {
            reason = "source ended";
            break;
        }
        if (st == PollStatus::Timeout) {
            progress_ns_.store(produced, std::memory_order_release);
            update_rate(produced);
            continue;
        }
        const std::int64_t n = from_source_.load(std::memory_order_relaxed) + 1;
        from_source_.store(n, std::memory_order_relaxed);
        if (frame.host_time_us == 0) frame.host_time_us = unix_time_us();

        TrackerState now = tracker_state(frame, options_.hand);
        if (now != state) {
            state = now;
            tracker_.store(static_cast<int>(now), std::memory_order_relaxed);
            push_event(CaptureEventKind::Tracker, std::string("tracker: ") + to_string(now));
        }
        // docs/recording.md 6.2: keep only the chosen hands.
        if (options_.hand != HandChoice::Both) {
            const HandType want = options_.hand == HandChoice::Right ? HandType::Right : HandType::Left;
            std::size_t k = 0;
            for (std::size_t i = 0; i < frame.hands.size(); ++i)
                if (frame.hands[i].type == want) {
                    if (k != i) frame.hands[k] = frame.hands[i];
                    ++k;
                }
            frame.hands.resize(k);
        }
        if (frame.hands.size() > static_cast<std::size_t>(kTakeMaxHands))
            bump(hands_dropped_, static_cast<std::int64_t>(frame.hands.size()) - kTakeMaxHands);
        CaptureRecord& r = scratch_;
        r.produced_ns = produced;
        r.source_index = n;
        r.drops_before = dropped_.load(std::memory_order_relaxed);
        r.hands_dropped_before = hands_dropped_.load(std::memory_order_relaxed);
        r.header = encode_frame_header(frame);
        for (int i = 0; i < r.header.hand_count; ++i) encode_hand(frame.hands[static_cast<std::size_t>(i)], r.hands[i]);
        const std::size_t used = r.used_bytes();
        latest_.store(r, used);
        auto fill = [&](CaptureRecord& slot) { std::memcpy(static_cast<void*>(&slot), &r, used); };
        bool pushed = frames_.try_push(fill);
        while (!pushed && options_.block_when_full && stop_state_.load(std::memory_order_relaxed) == 0) {
            std::this_thread::sleep_for(std::chrono::microseconds(200));
            pushed = frames_.try_push(fill);
        }
        bump(pushed ? queued_ : dropped_);
        const std::int64_t done = steady_ns();
        work_ns_.record(done - produced);
        progress_ns_.store(done, std::memory_order_release);
        if (!anchored) {
            anchored = true;  // the first frame only sets where source time starts
            anchor_us = last_us = frame.timestamp_us;
        } else {
            ++window_frames;
            last_us = frame.timestamp_us;
        }
        update_rate(done);
        if (options_.max_frames > 0 && n >= options_.max_frames) {
            reason = "frame count reached";
            break;
        }
    }
    try {
        source_->close();
    } catch (...) {}
    for (auto& e : source_->take_events()) push_event(CaptureEventKind::Source, e.text, e.error);
    progress_ns_.store(steady_ns(), std::memory_order_release);
    finish(reason.empty() ? "stopped" : reason, failed);
}

}  // namespace rosemotion::capture
