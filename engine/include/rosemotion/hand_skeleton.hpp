// The 27-node hand skeleton of docs/pipeline.md 1 and the joint-angle solver
// of docs/pipeline.md 2-3.
#pragma once

#include "rosemotion/hand.hpp"
#include "rosemotion/motion.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace rosemotion {

constexpr int kHandNodes = 27;

/// Node names for a hand side ("Right..." or "Left..."); index = node id.
const std::array<std::string, kHandNodes>& hand_node_names(HandType side);
/// Parent of each node (-1 for Leap_Root).
const std::array<int, kHandNodes>& hand_node_parents();
/// True for the five _Nub end sites.
bool hand_node_is_end(int node);
/// The 27 nodes as a Skeleton (names, parents, end sites), offsets zero.
Skeleton hand_skeleton_layout(HandType side);
/// Where a node's basis and bone come from: -1 root, -2 arm, -3 palm,
/// else finger*4 + bone.
int hand_node_source(int node);

enum class ReferenceMode { FirstFrame, AnyBodyHorizontal, AnyBodyVertical };
const char* to_string(ReferenceMode m);
std::optional<ReferenceMode> parse_reference_mode(const std::string& s);

/// The AnyBody neutral pose ("Axes0" row-major and "r0"/"r" in metres), per
/// node name, from assets/anybody_neutral_{horizontal,vertical}.json.
struct NeutralPose {
    std::array<Mat3, kHandNodes> axes0;   ///< identity for nodes not in the file
    std::array<Vec3, kHandNodes> r0_m;
    std::array<bool, kHandNodes> present{};
};
/// Loads the pose shipped with the program (looked up next to the
/// executable, in the source tree's assets/, or $ROSEMOTION_ASSETS).
const NeutralPose& anybody_neutral_pose(ReferenceMode mode);
NeutralPose parse_neutral_pose(const std::string& json_text, const std::string& file);

struct SolveOptions {
    ReferenceMode reference = ReferenceMode::FirstFrame;
    HandType hand = HandType::Right;
    double fps = 0;              ///< frame-rate throttle (pipeline.md 7); 0: every frame
    int range_first = 0;         ///< 1-based, inclusive, over accepted frames; 0: from the start
    int range_last = 0;          ///< 0: to the end
};

/// Per accepted frame: every node's basis and world position (legacy
/// right-hand convention after mirroring), ready for the angle math.
struct HandTrack {
    HandType side = HandType::Right;
    std::vector<std::int64_t> timestamps_us;     ///< per accepted frame
    std::vector<int> source_frames;              ///< index into Take::frames
    std::vector<std::array<Mat3, kHandNodes>> bases;
    std::vector<std::array<Vec3, kHandNodes>> positions;  ///< world position of each node's joint, mm
    bool arm_estimated = false;
    int frames() const { return static_cast<int>(timestamps_us.size()); }
};

/// Picks the chosen hand from each frame (wherever it is in the hand list),
/// applies the frame-rate throttle and range, mirrors left hands, and builds
/// every node's basis and position. Throws InputError if no frame has the hand.
HandTrack extract_hand_track(const Take& take, const SolveOptions& options);

struct SolveResult {
    HandTrack track;
    Skeleton skeleton;                    ///< 27 nodes, rest offsets in mm
    std::vector<double> angles_deg;       ///< frames x 27 x 3 (X, Y, Z rotation)
    std::vector<double> times_s;          ///< from the first accepted frame
    double fps = 0;                       ///< frame rate of the result
    int frames() const { return static_cast<int>(times_s.size()); }
    const double* angles(int f, int node) const { return angles_deg.data() + (f * kHandNodes + node) * 3; }
};

/// Reference bases A_x for the chosen mode.
std::array<Mat3, kHandNodes> reference_bases(const HandTrack& track, ReferenceMode mode);

/// The fast solver: angles of every frame (pipeline.md 3).
SolveResult solve(const Take& take, const SolveOptions& options);
/// Angle computation over an extracted track with given reference bases.
void solve_angles(const HandTrack& track, const std::array<Mat3, kHandNodes>& reference,
                  std::vector<double>& angles_deg);
/// The plain double implementation of pipeline.md 3, node by node, kept as
/// the oracle for the fast path.
void solve_angles_reference(const HandTrack& track, const std::array<Mat3, kHandNodes>& reference,
                            std::vector<double>& angles_deg);
/// pipeline.md 3 Cardan extraction: angles (degrees) of L = Rx(a)Ry(b)Rz(c)
/// from R = L^T, with the two-solution choice.
Vec3 cardan_xyz_from_r(const Mat3& R);

enum class BvhChannels { Rotation, Position };
/// The motion of a solve: rotation mode (root 6 channels, others 3) or
/// position mode (6 channels everywhere, OFFSET 0, positions in the parent's
/// animated frame; pipeline.md 4).
Motion to_motion(const SolveResult& result, BvhChannels channels);

}  // namespace rosemotion
