// One interface for everything that produces tracked frames: live devices
// (LeapC, the Leap WebSocket service), the synthetic hand and the replay of
// a recording. A Capture (capture.hpp) drives a source from its own thread:
// open(), then poll() until it ends or is stopped, then close(); all three on
// that thread (LeapC allows one polling thread only).
#pragma once

#include "model/hand.hpp"

#include <memory>
#include <string>
#include <vector>

namespace rosemotion::capture {

enum class PollStatus {
    Frame,    ///< `out` holds a new frame
    Timeout,  ///< nothing within the timeout (keep polling)
    Ended,    ///< a finite source has no more frames
};

/// Something worth telling the user: connection made or lost, device
/// attached, a message the source could not parse...
struct SourceEvent {
    std::string text;
    bool error = false;
};

class FrameSource {
public:
    virtual ~FrameSource() = default;
    /// How the user named it, e.g. "synthetic:fist", "ws://127.0.0.1:6437/v6.json".
    virtual std::string name() const = 0;
    /// What is on the other end (service and device versions, serial, the
    /// synthetic hand's settings). May change after open() or reconnection.
    virtual std::string device() const { return {}; }
    /// The source's own frame rate if it has one (synthetic, replay), else 0.
    virtual double nominal_rate_hz() const { return 0; }
    /// Prepares the source. Throws std::runtime_error when it cannot work at
    /// all (library missing, file unreadable); a service that is merely not
    /// reachable yet is not an error (the source keeps trying and says so).
    virtual void open() {}
    /// Waits at most `timeout_ms` for the next frame. Sources set
    /// Frame::timestamp_us (device clock); host_time_us may be left 0 for the
    /// capture thread to stamp.
    virtual PollStatus poll(Frame& out, int timeout_ms) = 0;
    virtual void close() {}

    /// Events since the last call.
    std::vector<SourceEvent> take_events() {
        std::vector<SourceEvent> e;
        e.swap(events_);
        return e;
    }

protected:
    void emit(std::string text, bool error = false) { events_.push_back({std::move(text), error}); }

private:
    std::vector<SourceEvent> events_;
};

}  // namespace rosemotion::capture
