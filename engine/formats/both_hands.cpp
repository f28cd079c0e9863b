#include "formats/both_hands.hpp"

#include "solve/two_hands.hpp"
#include "util/error.hpp"

#include <map>

namespace rosemotion {

BothHands solve_both_hands(const TrackCache& cache, std::span<const int> frames, SolveOptions options,
                           const std::string& path) {
    BothHands out;
    for (HandType side : {HandType::Right, HandType::Left}) {
        if (cache.rows(side) == 0) continue;
        options.hand = side;
        SolveResult r;
        try {
            r = solve(cache, frames, options);
        } catch (const InputError&) {
            continue;  // no frame of this side in the frames or the range
        }
        if (r.frames() == 0) continue;
        out.accepted += (out.accepted.empty() ? "" : ", ") + std::to_string(r.frames()) + " " + to_string(side);
        out.sides.push_back(std::move(r));
    }
    if (out.sides.empty()) throw InputError(path, "no frame has a hand");
    return out;
}

std::vector<SideAngles> both_hands_angles(const BothHands& both, ArmEstimate arm) {
    std::vector<SideAngles> sides;
    for (const SolveResult& r : both.sides) {
        SideAngles s;
        s.table = angles_of(r, arm);
        s.timestamps_us = r.track.timestamps_us;
        sides.push_back(std::move(s));
    }
    return sides;
}

BothHandsMotion both_hands_motion(const BothHands& both, BvhChannels channels) {
    std::vector<HandMotion> sides;
    std::map<int, std::int64_t> time_of;  // source frame -> timestamp
    for (const SolveResult& r : both.sides) {
        sides.push_back({to_motion(r, channels), r.track.source_frames});
        for (int i = 0; i < r.frames(); ++i)
            time_of[r.track.source_frames[static_cast<std::size_t>(i)]] =
                r.track.timestamps_us[static_cast<std::size_t>(i)];
    }
    BothHandsMotion out;
    std::vector<std::vector<int>> held;
    out.motion = merge_hand_motions(sides, held);
    for (std::size_t s = 0; s < held.size(); ++s)
        if (!held[s].empty())
            out.notes.push_back(std::string("the ") + to_string(both.sides[s].track.side) + " hand is missing in " +
                                std::to_string(held[s].size()) + " of " + std::to_string(out.motion.frames) +
                                " frames (" + frame_ranges(held[s]) + "); it holds its last pose there");
    for (const auto& [f, t] : time_of) out.times_s.push_back(static_cast<double>(t - time_of.begin()->second) * 1e-6);
    return out;
}

std::string frame_ranges(const std::vector<int>& frames) {
    std::string out;
    for (std::size_t i = 0; i < frames.size();) {
        std::size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        out += (out.empty() ? "frames " : ", ") + std::to_string(frames[i] + 1) +
               (j > i ? "-" + std::to_string(frames[j] + 1) : "");
        i = j + 1;
    }
    return out;
}

}  // namespace rosemotion
