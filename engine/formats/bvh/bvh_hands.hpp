// The hands of a body BVH (docs/bvh.md 4.7): finding each hand joint and its
// finger chains by name, and mapping a hand onto the 27-node hand skeleton
// of docs/skeleton.md 3 as a take (joint positions by forward kinematics,
// bases rebuilt from them, missing metacarpal bases estimated), so that the
// solver and every exporter can use finger data of a full-body suit.
#pragma once

#include "formats/bvh/bvh_reader.hpp"
#include "model/hand.hpp"

#include <string>
#include <vector>

namespace rosemotion {

/// One hand joint of a skeleton and the digits found under it.
struct BvhHandChains {
    int joint = -1;  ///< the hand (wrist) joint
    int elbow = -1;  ///< the joint the elbow is taken from (-1: none above the hand)
    int side = 0;    ///< -1 left, +1 right, 0 the names do not say
    std::string name;
    /// Per digit (thumb .. pinky): the chain's points from the hand outward,
    /// as joint indices (an end site for the tip where there is one); points
    /// that coincide with the previous one in the rest pose are dropped.
    std::vector<int> chain[5];
    int finger_joints = 0;  ///< joints under the hand named like a digit (end sites not counted)
    int digits = 0;         ///< digits with at least one joint
    /// The finger chains start at one shared point (a hub at the carpus, as
    /// in Leap's own BVH export): that point is each finger's carpal base.
    bool hub = false;
    /// Empty when the hand maps onto the 27-node hand; else why it cannot
    /// ("the middle finger has no joints; ...").
    std::string unmappable;
    /// The points of a chain the mapping uses (docs/bvh.md 4.7): a finger's
    /// last 5 (carpal base, MCP, PIP, DIP, tip) or last 4 (no carpal base:
    /// estimated), the thumb's last 4 (CMC, MCP, IP, tip).
    std::vector<int> used(int digit) const;
    /// A finger (index..pinky) chain that starts at the carpal base.
    bool has_metacarpal(int digit) const;
};

/// The digit (0 thumb .. 4 pinky) a joint name names, or -1: thumb, index,
/// middle/mid, ring, pinky/little; Xsens' First..Fifth; 3ds Max Biped's
/// FingerN (Finger0 = thumb). A ':' namespace prefix is ignored.
int bvh_digit_of(const std::string& joint_name);
/// The side a hand joint's name says: -1 left, +1 right, 0 none
/// (render::body_side_of, plus "lhand"/"rhand").
int bvh_hand_side_of(const std::string& joint_name);

/// Every hand joint of a skeleton (a joint named like a hand, not a digit,
/// not an end stub, whose parent is not a hand joint), in file order, with
/// its chains. The 27-node hand skeleton's RightHand / LeftHand is found
/// too (and maps onto itself).
std::vector<BvhHandChains> find_bvh_hands(const Skeleton& skeleton);

/// What info prints for the hands of a skeleton (one line).
std::string describe_bvh_hands(const Skeleton& skeleton);

/// How bvh_hand_take mapped the hands (for messages and tests).
struct BvhHandMap {
    std::vector<BvhHandChains> hands;  ///< the mapped hands, in the order asked
    double mm_per_unit = 1;            ///< file length unit in mm (the unit guess)
    std::string unit;                  ///< "cm", ...
    bool z_up = false;                 ///< the file was turned to +Y up
};

/// The hands of `sides` (one or two) of a body BVH as a take: per BVH frame
/// one Frame at f x Frame Time, each hand's joints at the forward-kinematics
/// positions of its mapped joints (in mm, +Y up: the unit and up-axis guess
/// of guess_bvh_frame), palm normal and direction from the wrist and the
/// knuckles, bone bases rebuilt from the positions (reconstruct_bone_bases),
/// carpal bases estimated where a finger chain starts at the knuckle
/// (estimate_carpal_bases), the arm from the joint above the hand (its roll
/// carried by that joint's rotation). TakeInfo says all of it. Throws
/// InputError naming `file` when a side has no hand or its hand cannot be
/// mapped.
Take bvh_hand_take(const Motion& motion, const std::vector<HandType>& sides, const std::string& file,
                   BvhHandMap* map = nullptr);

}  // namespace rosemotion
