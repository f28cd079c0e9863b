// Reference poses the joint angles are measured from (docs/skeleton.md 4.1):
// the first accepted frame, or the AnyBody hand model's neutral pose.
#pragma once

#include "model/hand_skeleton.hpp"

#include <array>
#include <optional>
#include <string>

namespace rosemotion {

enum class ReferenceMode { FirstFrame, AnyBodyHorizontal, AnyBodyVertical };
const char* to_string(ReferenceMode m);
std::optional<ReferenceMode> parse_reference_mode(const std::string& s);

/// The AnyBody neutral pose ("Axes0" row-major and "r0"/"r" in metres), per
/// node name, from assets/anybody_neutral_{horizontal,vertical}.json.
struct NeutralPose {
    std::array<Mat3, kHandNodes> axes0;  ///< identity for nodes not in the file
    std::array<Vec3, kHandNodes> r0_m;
    std::array<bool, kHandNodes> present{};
};
/// Loads the pose shipped with the program (looked up next to the
/// executable, in the source tree's assets/, or $ROSEMOTION_ASSETS).
const NeutralPose& anybody_neutral_pose(ReferenceMode mode);
NeutralPose parse_neutral_pose(const std::string& json_text, const std::string& file);

}  // namespace rosemotion
