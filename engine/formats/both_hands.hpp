// Both hands of a recording in one output (`convert --hand both` and the
// editor's export panel with Hand: Both; docs/angles.md 6, docs/bvh.md 4.6):
// each side is solved on its own, then the sides go into one CSV table or
// one BVH / glTF hierarchy.
#pragma once

#include "formats/csv/angles_csv.hpp"
#include "solve/solver.hpp"

#include <span>
#include <string>
#include <vector>

namespace rosemotion {

struct BothHands {
    std::vector<SolveResult> sides;  ///< right, then left: each side the frames hold
    std::string accepted;            ///< frames accepted per side: "410 right, 388 left"
};

/// Each side that `cache` holds, solved over `frames` with `options` (its
/// hand replaced; its own first accepted frame, the same in/out range). A
/// side without a frame there is left out; none at all throws InputError
/// naming `path` ("no frame has a hand").
BothHands solve_both_hands(const TrackCache& cache, std::span<const int> frames, SolveOptions options,
                           const std::string& path);

/// The sides' tables for format_angles_csv / write_angles_csv of both hands.
std::vector<SideAngles> both_hands_angles(const BothHands& both, ArmEstimate arm);

struct BothHandsMotion {
    Motion motion;                   ///< merge_hand_motions of the sides' to_motion
    std::vector<double> times_s;     ///< per merged frame, from the first
    std::vector<std::string> notes;  ///< a side held over frames where it is missing
};
/// One hierarchy of both hands (a missing hand holds its last pose there).
BothHandsMotion both_hands_motion(const BothHands& both, BvhChannels channels);

/// 0-based frames as 1-based ranges: "frames 40-49, 60".
std::string frame_ranges(const std::vector<int>& frames);

}  // namespace rosemotion
