// C3D writer (docs/c3d.md): POINT data of a marker table in the Intel
// (processor type 84), floating-point form (negative POINT:SCALE), with the
// POINT, ANALOG and TRIAL parameter groups. Positions in mm, turned from the
// Leap frame (+y up) into the usual Z-up lab frame: C3D (X, Y, Z) = Leap
// (x, -z, y). Missing points (gaps) are X = Y = Z = 0 with residual -1.
#pragma once

#include "formats/opensim/opensim.hpp"

#include <string>

namespace rosemotion {

/// The point label of a node (docs/c3d.md 1): at most 16 characters and
/// unique over both hands: "R_" / "L_" and the node name without its side
/// and "Hand" prefix ("RightHandIndex4_Nub" -> "R_Index4_Nub",
/// "RightElbow" -> "R_Elbow", "Leap_Root" -> "R_Root").
std::string c3d_label(const std::string& node, HandType side);

/// The whole file.
/// Throws std::invalid_argument without frames or with more than 255 points.
std::string format_c3d(const MarkerTable& table);
void write_c3d(const std::string& path, const MarkerTable& table);

/// Leap (mm, +y up) to the C3D lab frame (mm, +Z up), see the file comment.
inline Vec3 leap_to_c3d(Vec3 p) { return {p.x, -p.z, p.y}; }

}  // namespace rosemotion
