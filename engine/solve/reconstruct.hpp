// Bone bases from joint positions alone (docs/skeleton.md 7, hinge-axis method),
// for recordings that carry no `bases`.
#pragma once

#include "model/hand.hpp"

namespace rosemotion {

/// What the reconstruction keeps from one frame to the next (docs/skeleton.md
/// 7.2): per hand side, the hand's id and each digit's hinge axis of the last
/// rebuilt frame, in that hand's palm frame. One per stream of frames (a
/// recording read in order, a live connection); a default one knows nothing.
struct ReconstructHistory {
    struct Side {
        bool valid = false;
        std::int64_t id = 0;
        Vec3 hinge[5];  ///< (palm x, dorsal, palm z) coordinates, right-hand form
    };
    Side sides[2];  ///< [0] left, [1] right
};

/// Fills every bone basis of `hand` (legacy convention for its type) from its
/// joint positions, palm normal and direction. Zero-length bones (the thumb
/// metacarpal) get the basis of the next bone. With `history`, the previous
/// frame of the same hand (same side and id) settles what this frame leaves
/// ambiguous, and the history is updated.
void reconstruct_bone_bases(Hand& hand, ReconstructHistory* history = nullptr);

/// The legacy hand (palm) basis: x = +-(n x d) toward the pinky, y = -n, z = -d.
Mat3 palm_basis(const Hand& hand);
/// The same from the palm normal and direction of a hand of side `type`.
Mat3 palm_basis(Vec3 normal, Vec3 direction, HandType type);

}  // namespace rosemotion
