// Replay of recordings and takes (replay.hpp).
#include "capture/replay.hpp"

#include "capture/capture.hpp"
#include "formats/take/take_file.hpp"
#include "util/error.hpp"

#include <time.h>
#include <algorithm>
#include <cerrno>
#include <cmath>

namespace rosemotion::capture {

ReplaySource::ReplaySource(ReplayOptions options) : options_(std::move(options)) {
    if (options_.speed < 0 || !std::isfinite(options_.speed)) throw std::invalid_argument("replay speed must be >= 0");
}

void ReplaySource::open() {
    take_ = read_take_or_recording(options_.path);
    if (take_.frames.empty()) throw InputError(options_.path, "nothing to replay: the file holds no frames");
    device_ = "replay of " + take_.info.format + (take_.info.device.empty() ? "" : ", " + take_.info.device);
    const auto& f = take_.frames;
    const std::int64_t span = f.back().timestamp_us - f.front().timestamp_us;
    rate_ = f.size() > 1 && span > 0 ? (static_cast<double>(f.size()) - 1) / (static_cast<double>(span) * 1e-6) : 0;
    // A loop continues one median frame interval after the last frame.
    std::vector<std::int64_t> gaps;
    for (std::size_t i = 1; i < f.size(); ++i) gaps.push_back(f[i].timestamp_us - f[i - 1].timestamp_us);
    std::int64_t median = 10000;
    if (!gaps.empty()) {
        std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
        median = std::max<std::int64_t>(1, gaps[gaps.size() / 2]);
    }
    cycle_us_ = span + median;
    cycle_ids_ = f.back().id - f.front().id + 1;
    next_ = 0;
    loop_ = 0;
    loop_ts_offset_ = loop_id_offset_ = 0;
    start_ns_ = steady_ns();
    for (auto& w : take_.info.warnings) emit("replay: " + w);
}

PollStatus ReplaySource::poll(Frame& out, int timeout_ms) {
    if (next_ >= take_.frames.size()) {
        if (!options_.loop) return PollStatus::Ended;
        next_ = 0;
        ++loop_;
        loop_ts_offset_ += cycle_us_;
        loop_id_offset_ += cycle_ids_;
        emit("replay: loop " + std::to_string(loop_ + 1));
    }
    const Frame& f = take_.frames[next_];
    if (options_.speed > 0) {
        const double take_us =
            static_cast<double>(f.timestamp_us - take_.frames.front().timestamp_us + loop_ts_offset_);
        const std::int64_t due = start_ns_ + static_cast<std::int64_t>(std::llround(take_us * 1000.0 / options_.speed));
        const std::int64_t now = steady_ns();
        if (now < due) {
            const std::int64_t wake =
                std::min<std::int64_t>(due, now + static_cast<std::int64_t>(timeout_ms) * 1000000);
            timespec ts{static_cast<time_t>(wake / 1000000000), static_cast<long>(wake % 1000000000)};
            while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
            if (wake < due) return PollStatus::Timeout;
        }
    }
    out = f;
    out.timestamp_us += loop_ts_offset_;
    out.id += loop_id_offset_;
    out.host_time_us = 0;  // stamped on arrival, as for a device
    ++next_;
    return PollStatus::Frame;
}

}  // namespace rosemotion::capture
