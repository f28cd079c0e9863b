// The recorder (recorder.hpp): the drain thread, the recording commands, the
// event history.
#include "capture/recorder.hpp"

#include <unistd.h>

#include "model/throttle.hpp"

#include <pthread.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace rosemotion::capture {

const char* to_string(RecorderEventKind k) {
    switch (k) {
        case RecorderEventKind::Opening:
            return "opening";
        case RecorderEventKind::Open:
            return "open";
        case RecorderEventKind::Device:
            return "device";
        case RecorderEventKind::Tracker:
            return "tracker";
        case RecorderEventKind::Source:
            return "source";
        case RecorderEventKind::Error:
            return "error";
        case RecorderEventKind::Stopped:
            return "stopped";
        case RecorderEventKind::RecordingStarted:
            return "recording started";
        case RecorderEventKind::RecordingFailed:
            return "recording failed";
        case RecorderEventKind::RecordingStopped:
            return "recording stopped";
    }
    return "?";
}

/// The open recording (drain thread only).
struct Recorder::Take {
    std::uint64_t number = 0;
    std::string path;
    std::unique_ptr<TakeWriter> writer;
    std::int64_t from_ns = 0;  // frames produced before this are not part of it
    std::int64_t max_frames = 0;
    std::int64_t max_take_time_us = 0;
    std::int64_t frames = 0, first_ts = 0, last_ts = 0, first_index = 0, last_index = 0;
    std::int64_t drops_at_open = 0, hands_dropped_at_open = 0;
    bool stop_source_at_limit = false;
    std::string limit_reason;   // set when a limit was reached and the take waits for the source's end
    FrameThrottle throttle{0};  // docs/recording.md 6.3 state (set per take)
};

namespace {

// This machine's name for the take's metadata ("" when it has none).
std::string host_name() {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0) return {};
    return buf;
}

}  // namespace

namespace {
CaptureOptions capture_options(const RecorderOptions& o) {
    CaptureOptions c;
    c.hand = o.hand;
    c.max_frames = o.max_frames;
    c.ring_capacity = o.ring_capacity;
    c.poll_timeout_ms = o.poll_timeout_ms;
    c.block_when_full = o.block_when_full;
    return c;
}

std::string name_of(const FrameSource* s) { return s ? s->name() : std::string(); }
double rate_of(const FrameSource* s) { return s ? s->nominal_rate_hz() : 0; }
}  // namespace

Recorder::Recorder(std::unique_ptr<FrameSource> source, RecorderOptions options)
    : options_(std::move(options)),
      source_name_(name_of(source.get())),
      nominal_rate_hz_(rate_of(source.get())),
      capture_(std::move(source), capture_options(options_)) {
    publish_stats();
}

Recorder::~Recorder() {
    stop("stopped");
    join();
}

void Recorder::start() {
    if (started_.exchange(true)) throw std::logic_error("Recorder::start called twice");
    capture_.start();
    drain_ = std::thread([this] { drain_main(); });
}

std::uint64_t Recorder::start_recording(RecordingRequest request) {
    Command c;
    c.kind = Command::Kind::Start;
    c.at_ns = started_.load() ? steady_ns() : 0;
    c.request = std::move(request);
    std::lock_guard<std::mutex> lock(command_mutex_);
    c.number = next_number_++;
    const std::uint64_t n = c.number;
    if (drain_done_) {  // nobody will carry it out
        RecordingSummary s;
        s.number = n;
        s.path = c.request.path;
        s.error = "the recorder has stopped";
        finish_recording(std::move(s));
        return n;
    }
    commands_.push_back(std::move(c));
    commands_pending_.store(true, std::memory_order_release);
    return n;
}

void Recorder::stop_recording(const std::string& reason) {
    Command c;
    c.kind = Command::Kind::Stop;
    c.at_ns = steady_ns();
    c.reason = reason;
    std::lock_guard<std::mutex> lock(command_mutex_);
    commands_.push_back(std::move(c));
    commands_pending_.store(true, std::memory_order_release);
}

void Recorder::stop(const std::string& reason) { capture_.request_stop(reason); }

void Recorder::join() {
    capture_.join();
    if (drain_.joinable()) drain_.join();
}

RecorderStats Recorder::stats() const {
    RecorderStats s;
    s.capture = capture_.stats();
    DrainStats d{};
    if (drain_stats_.load(d)) {
        s.recording = d.recording;
        s.recording_number = d.recording_number;
        s.take_frames = d.take_frames;
        s.take_time_s = d.take_frames > 0 ? static_cast<double>(d.take_last_ts - d.take_first_ts) * 1e-6 : 0;
        s.take_bytes = d.take_bytes;
        s.take_dropped = d.take_dropped;
        s.frames_recorded = d.frames_recorded;
        s.frames_drained = d.frames_drained;
        s.finished = d.finished;
    }
    return s;
}

std::vector<RecorderEvent> Recorder::events_since(std::uint64_t& cursor, std::uint64_t* missed) const {
    std::lock_guard<std::mutex> lock(event_mutex_);
    std::vector<RecorderEvent> out;
    std::uint64_t lost = 0;
    if (!events_.empty() && cursor < events_.front().sequence)
        lost = events_.front().sequence - std::max<std::uint64_t>(cursor, 1);
    for (const auto& e : events_)
        if (e.sequence >= cursor) out.push_back(e);
    if (!out.empty())
        cursor = out.back().sequence + 1;
    else if (cursor < next_event_ && events_.empty())
        cursor = next_event_;
    if (missed) *missed = lost;
    return out;
}

std::optional<RecordingSummary> Recorder::last_recording() const {
    std::lock_guard<std::mutex> lock(event_mutex_);
    if (summaries_.empty()) return std::nullopt;
    return summaries_.back();
}

std::vector<RecordingSummary> Recorder::recordings() const {
    std::lock_guard<std::mutex> lock(event_mutex_);
    return summaries_;
}

// ---- drain thread ------------------------------------------------------------------

void Recorder::add_event(RecorderEvent e) {
    if (e.host_time_us == 0) e.host_time_us = unix_time_us();
    std::lock_guard<std::mutex> lock(event_mutex_);
    e.sequence = next_event_++;
    events_.push_back(std::move(e));
    while (events_.size() > std::max<std::size_t>(1, options_.event_history)) events_.pop_front();
}

void Recorder::finish_recording(RecordingSummary s) {
    RecorderEvent e;
    e.recording = s.number;
    e.kind = s.started ? RecorderEventKind::RecordingStopped : RecorderEventKind::RecordingFailed;
    e.error = !s.error.empty();
    e.text = s.started ? s.stop_reason + (s.error.empty() ? "" : " (" + s.error + ")") : s.error;
    {
        std::lock_guard<std::mutex> lock(event_mutex_);
        summaries_.push_back(std::move(s));
    }
    add_event(std::move(e));
}

void Recorder::publish_stats(bool finished) {
    DrainStats d{};
    d.recording = take_ != nullptr;
    d.frames_recorded = frames_recorded_;
    d.frames_drained = frames_drained_;
    d.finished = finished;
    std::optional<RecordingSummary> last;
    if (take_) {
        d.recording_number = take_->number;
        d.take_frames = take_->frames;
        d.take_first_ts = take_->first_ts;
        d.take_last_ts = take_->last_ts;
        d.take_bytes = take_->writer->bytes_written();
        d.take_dropped = capture_.stats().frames_dropped - take_->drops_at_open;
    } else {
        std::lock_guard<std::mutex> lock(event_mutex_);
        if (!summaries_.empty()) {
            const RecordingSummary& s = summaries_.back();
            d.recording_number = s.number;
            d.take_frames = s.frames_recorded;
            d.take_first_ts = s.first_timestamp_us;
            d.take_last_ts = s.last_timestamp_us;
            d.take_bytes = s.bytes;
            d.take_dropped = s.frames_dropped;
        }
    }
    drain_stats_.store(d);
}

void Recorder::fail_pending(const std::string& why) {
    if (!pending_start_) return;
    RecordingSummary s;
    s.number = pending_start_->number;
    s.path = pending_start_->request.path;
    s.error = why;
    pending_start_.reset();
    finish_recording(std::move(s));
}

// Creates the take of the pending request (the source is open by now).
void Recorder::open_take() {
    Command c = std::move(*pending_start_);
    pending_start_.reset();
    RecordingRequest& rq = c.request;
    TakeMetadata m = rq.metadata;
    if (m.source.empty()) m.source = source_name_;
    if (m.device.empty()) m.device = capture_.device();
    if (m.hand.empty() || m.hand == "both") m.hand = to_string(options_.hand);
    if (m.fps_setting == 0) m.fps_setting = options_.fps;
    if (m.nominal_rate_hz == 0) m.nominal_rate_hz = nominal_rate_hz_;
    if (m.start_unix_us == 0) m.start_unix_us = unix_time_us();
    if (m.start_time.empty()) m.start_time = iso8601_utc(m.start_unix_us);
    if (m.host.empty()) m.host = host_name();
    if (m.writer.empty()) m.writer = "rosemotion " ROSEMOTION_VERSION;
    auto t = std::make_unique<Take>();
    t->number = c.number;
    t->path = rq.path;
    t->from_ns = c.at_ns;
    t->max_frames = rq.max_frames;
    t->throttle = FrameThrottle(options_.fps);
    t->stop_source_at_limit = rq.stop_source_at_limit;
    t->max_take_time_us =
        rq.max_take_time_s > 0 ? static_cast<std::int64_t>(std::llround(rq.max_take_time_s * 1e6)) : 0;
    const CaptureStats cs = capture_.stats();
    t->drops_at_open = cs.frames_dropped;
    t->hands_dropped_at_open = cs.hands_dropped;
    try {
        t->writer = std::make_unique<TakeWriter>(rq.path, m, rq.writer);
    } catch (const std::exception& e) {
        RecordingSummary s;
        s.number = c.number;
        s.path = rq.path;
        s.error = e.what();
        finish_recording(std::move(s));
        return;
    }
    take_ = std::move(t);
    RecorderEvent e;
    e.kind = RecorderEventKind::RecordingStarted;
    e.recording = take_->number;
    e.text = take_->path;
    add_event(std::move(e));
}

void Recorder::close_take(std::string reason, std::int64_t drops_now, std::int64_t hands_dropped_now) {
    pending_stop_.reset();
    if (!take_) return;
    std::unique_ptr<Take> t = std::move(take_);
    RecordingSummary s;
    s.number = t->number;
    s.path = t->path;
    s.started = true;
    s.stop_reason = reason;
    s.frames_recorded = t->frames;
    s.frames_from_source = t->frames > 0 ? t->last_index - t->first_index + 1 : 0;
    s.frames_dropped = drops_now - t->drops_at_open;
    s.hands_dropped = hands_dropped_now - t->hands_dropped_at_open;
    s.first_timestamp_us = t->first_ts;
    s.last_timestamp_us = t->last_ts;
    TakeEnd end;
    end.stop_reason = reason;
    end.end_unix_us = unix_time_us();
    end.frames_from_source = s.frames_from_source;
    end.frames_recorded = s.frames_recorded;
    end.frames_dropped = s.frames_dropped;
    end.hands_dropped = s.hands_dropped;
    end.device = capture_.device();
    try {
        t->writer->close(end);
    } catch (const std::exception& e) {
        s.error = e.what();
    }
    std::error_code ec;
    const auto size = std::filesystem::file_size(t->path, ec);
    s.bytes = ec ? t->writer->bytes_written() : static_cast<std::int64_t>(size);
    finish_recording(std::move(s));
}

void Recorder::handle_commands() {
    std::vector<Command> cmds;
    {
        std::lock_guard<std::mutex> lock(command_mutex_);
        cmds.swap(commands_);
        commands_pending_.store(false, std::memory_order_relaxed);
    }
    for (Command& c : cmds) {
        if (c.kind == Command::Kind::Start) {
            if (take_ || pending_start_) {
                RecordingSummary s;
                s.number = c.number;
                s.path = c.request.path;
                s.error = "a recording is already " + std::string(take_ ? "open" : "starting") + " (" +
                          (take_ ? take_->path : pending_start_->request.path) + ")";
                finish_recording(std::move(s));
                continue;
            }
            pending_start_ = std::move(c);
            if (capture_.stats().state == CaptureState::Streaming) open_take();
        } else if (pending_start_) {
            fail_pending("stopped before the source was open");
        } else if (take_ && !pending_stop_) {
            pending_stop_ = std::move(c);
        }
    }
}

void Recorder::handle_capture_event(const CaptureEvent& ce) {
    RecorderEvent e;
    e.kind = static_cast<RecorderEventKind>(static_cast<int>(ce.kind));
    e.host_time_us = ce.host_time_us;
    e.error = ce.error;
    e.bad_input = ce.bad_input;
    e.tracker = ce.tracker;
    e.text = ce.text;
    if (ce.kind == CaptureEventKind::Open && pending_start_ && !take_) open_take();
    if (take_ && (ce.kind == CaptureEventKind::Tracker || ce.kind == CaptureEventKind::Source ||
                  ce.kind == CaptureEventKind::Error || ce.kind == CaptureEventKind::Device))
        take_->writer->add_event(
            {ce.host_time_us, (ce.error && ce.kind == CaptureEventKind::Error ? "error: " : "") + e.text});
    add_event(std::move(e));
}

// One frame from the ring: into the open take when it belongs to it
// (production time, docs/recording.md 6.3, the recording's limits).
void Recorder::handle_frame(const CaptureRecord& r) {
    ++frames_drained_;
    ring_latency_.record(steady_ns() - r.produced_ns);
    if (options_.on_frame) options_.on_frame(r);
    if (pending_start_ && !take_) open_take();
    if (!take_) return;
    Take& t = *take_;
    if (r.produced_ns < t.from_ns || !t.limit_reason.empty()) return;
    if (pending_stop_ && r.produced_ns >= pending_stop_->at_ns) {
        close_take(pending_stop_->reason, r.drops_before, r.hands_dropped_before);
        return;
    }
    const std::int64_t ts = r.header.timestamp_us;
    if (t.throttle.limits()) {
        // docs/recording.md 6.3: a frame with a chosen hand with fingers, more
        // than floor(1e6/f) us after the last kept one (the first always).
        bool has_hand = false;
        for (int i = 0; i < r.header.hand_count && i < kTakeMaxHands; ++i)
            has_hand = has_hand || (r.hands[i].flags & 1);
        if (!has_hand || !t.throttle.accept(ts)) return;
    }
    if (t.max_take_time_us > 0 && t.frames > 0 && ts - t.first_ts > t.max_take_time_us) {
        limit_reached("duration reached", r);
        return;
    }
    if (t.frames == 0) {
        t.first_ts = ts;
        t.first_index = r.source_index;
    }
    t.writer->append(r.header, r.hands);
    ++t.frames;
    ++frames_recorded_;
    t.last_ts = ts;
    t.last_index = r.source_index;
    if (t.max_frames > 0 && t.frames >= t.max_frames) limit_reached("frame count reached", r);
}

void Recorder::limit_reached(const std::string& reason, const CaptureRecord& r) {
    if (!take_->stop_source_at_limit) {
        close_take(reason, r.drops_before, r.hands_dropped_before);
        return;
    }
    take_->limit_reason = reason;  // later frames are skipped; closed when the capture has ended
    capture_.request_stop(reason);
}

void Recorder::drain_main() {
    pthread_setname_np(pthread_self(), "rm-drain");
    CaptureRecord r;
    CaptureEvent ce;
    std::int64_t last_publish = 0;
    for (;;) {
        // Read before draining: once the capture has finished, both rings hold all it will ever queue.
        const bool capture_done = capture_.stats().finished;
        const std::int64_t progress = capture_.progress_ns();
        if (commands_pending_.load(std::memory_order_acquire)) handle_commands();
        while (capture_.pop_event(ce)) handle_capture_event(ce);
        bool any = false;
        while (capture_.pop(r)) {
            any = true;
            handle_frame(r);
            if (commands_pending_.load(std::memory_order_acquire)) handle_commands();
        }
        while (capture_.pop_event(ce)) handle_capture_event(ce);
        if (pending_stop_ && take_ && progress >= pending_stop_->at_ns) {
            const CaptureStats cs = capture_.stats();
            close_take(pending_stop_->reason, cs.frames_dropped, cs.hands_dropped);
        }
        if (capture_done) {
            const CaptureStats cs = capture_.stats();
            if (commands_pending_.load(std::memory_order_acquire)) handle_commands();
            if (take_) {
                std::string reason = pending_stop_                 ? pending_stop_->reason
                                     : take_->limit_reason.empty() ? cs.stop_reason
                                                                   : take_->limit_reason;
                close_take(reason, cs.frames_dropped, cs.hands_dropped);
            }
            fail_pending(cs.failed ? cs.stop_reason
                                   : "the source stopped (" + cs.stop_reason + ") before the take was opened");
            {
                std::lock_guard<std::mutex> lock(command_mutex_);
                drain_done_ = true;
            }
            handle_commands();  // requests that came meanwhile fail
            fail_pending("the recorder has stopped");
            publish_stats(true);
            return;
        }
        const std::int64_t now = steady_ns();
        if (any || now - last_publish > 20000000) {
            publish_stats();
            last_publish = now;
        }
        if (!any) std::this_thread::sleep_for(std::chrono::microseconds(options_.drain_period_us));
    }
}

}  // namespace rosemotion::capture
