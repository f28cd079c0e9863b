// Replay of a recording or take as if it came from a device: frames paced by
// their timestamps (times a speed factor, or as fast as possible), optionally
// looped with timestamps and ids continuing, host times stamped anew.
#pragma once

#include "capture/frame_source.hpp"

#include <string>

namespace rosemotion::capture {

struct ReplayOptions {
    std::string path;
    double speed = 1.0;  ///< 2 = twice as fast; 0 = as fast as possible
    bool loop = false;
};

class ReplaySource : public FrameSource {
public:
    explicit ReplaySource(ReplayOptions options);
    std::string name() const override { return "replay:" + options_.path; }
    std::string device() const override { return device_; }
    double nominal_rate_hz() const override { return rate_; }
    /// Reads the file (InputError for a bad one).
    void open() override;
    PollStatus poll(Frame& out, int timeout_ms) override;
    const Take& take() const { return take_; }

private:
    ReplayOptions options_;
    Take take_;
    std::string device_;
    double rate_ = 0;
    std::size_t next_ = 0;
    int loop_ = 0;
    std::int64_t loop_ts_offset_ = 0, loop_id_offset_ = 0, cycle_us_ = 0, cycle_ids_ = 0;
    std::int64_t start_ns_ = 0;
};

}  // namespace rosemotion::capture
