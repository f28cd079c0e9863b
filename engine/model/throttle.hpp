// The frame-rate throttle of docs/angles.md 5.2 (docs/recording.md 6.3), the
// one implementation the solver, BVH frame selection (select_frames) and the
// recorder share.
#pragma once

#include <cmath>
#include <cstdint>

namespace rosemotion {

/// With a frame-rate setting f > 0 a candidate frame is accepted when its
/// timestamp is MORE than floor(1e6 / f) us after the last accepted one's;
/// the first candidate is always accepted. f <= 0: every frame is accepted.
/// Feed it only the candidates (frames holding the chosen hand), in order.
class FrameThrottle {
public:
    explicit FrameThrottle(double fps) : min_gap_us_(fps > 0 ? static_cast<std::int64_t>(std::floor(1e6 / fps)) : -1) {}
    /// True (and the frame becomes the last accepted) if the frame passes.
    bool accept(std::int64_t timestamp_us) {
        if (any_ && min_gap_us_ >= 0 && !(timestamp_us - last_us_ > min_gap_us_)) return false;
        any_ = true;
        last_us_ = timestamp_us;
        return true;
    }
    bool limits() const { return min_gap_us_ >= 0; }

private:
    std::int64_t min_gap_us_;
    std::int64_t last_us_ = 0;
    bool any_ = false;
};

}  // namespace rosemotion
