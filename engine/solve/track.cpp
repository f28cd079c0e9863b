// Which frames a solve uses (docs/angles.md 5): hand choice, frame-rate
// throttle and range over a list of source frames of a TrackCache.
#include "solve/solver.hpp"

#include "model/throttle.hpp"
#include "util/error.hpp"

#include <algorithm>
#include <numeric>

namespace rosemotion {

std::vector<int> all_source_frames(int frames) {
    std::vector<int> v(static_cast<std::size_t>(frames));
    std::iota(v.begin(), v.end(), 0);
    return v;
}

HandTrack select_track(const TrackCache& cache, std::span<const int> source_frames, const SolveOptions& options) {
    const HandType side = options.hand;
    FrameThrottle throttle(options.fps);
    std::vector<int> rows;
    int accepted = 0;
    int anchor = -1;  // 5.3: the first accepted frame, before the range and list_in
    const int n = static_cast<int>(source_frames.size());
    const int end = options.list_out < 0 ? n : std::min(n, options.list_out + 1);
    for (int i = 0; i < end; ++i) {
        const int f = source_frames[static_cast<std::size_t>(i)];
        const int row = cache.row_of(side, f);
        if (row < 0) continue;                                  // 5.1: no hand of the chosen side with fingers
        if (!throttle.accept(cache.timestamp_us(f))) continue;  // 5.2
        if (anchor < 0) anchor = row;
        if (i < options.list_in) continue;
        ++accepted;
        if (options.range_first > 0 && accepted < options.range_first) continue;  // 5.3
        if (options.range_last > 0 && accepted > options.range_last) break;
        rows.push_back(row);
    }
    if (rows.empty()) {
        std::string what = std::string("no frame holds a ") + to_string(side) + " hand with fingers";
        if (options.range_first > 0 && accepted > 0)
            what = "the range starts at frame " + std::to_string(options.range_first) + " but only " +
                   std::to_string(accepted) + " frames were accepted";
        throw InputError(cache.source(), what);
    }
    return make_hand_track(cache.shared_from_this(), side, std::move(rows), anchor);
}

HandTrack extract_hand_track(const Take& take, const SolveOptions& options) {
    auto cache = TrackCache::build(take);
    return select_track(*cache, all_source_frames(cache->frames()), options);
}

}  // namespace rosemotion
