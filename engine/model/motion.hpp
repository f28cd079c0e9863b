// The skeletal motion model shared by every file format: a skeleton (names,
// parent indices, rest offsets, channel layout) and a motion (frames x
// channel values, plus the frame time), with forward kinematics.
//
// This is the in-memory form of a BVH file, of any dialect: any hierarchy,
// any channel order and count per joint. Rotation channel values are degrees;
// positions are in the file's unit (mm for files this project writes).
#pragma once

#include "model/math.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace rosemotion {

enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
const char* to_string(Channel c);
inline bool is_rotation(Channel c) { return c >= Channel::Xrotation; }
inline int channel_axis(Channel c) { return static_cast<int>(c) % 3; }

struct Joint {
    std::string name;  ///< end sites get "<parent>_Nub" style names from readers
    int parent = -1;   ///< index into Skeleton::joints, -1 for the root
    Vec3 offset;       ///< rest offset from the parent, file units
    std::vector<Channel> channels;
    bool end_site = false;  ///< BVH "End Site": no channels, no children
    int first_channel = 0;  ///< index of this joint's first value in a frame row
};

/// Joints in parent-before-child (file declaration) order.
struct Skeleton {
    std::vector<Joint> joints;

    int channel_count() const;
    int find(const std::string& name) const;  ///< -1 when absent
    /// Recomputes Joint::first_channel from the channel lists.
    void assign_channel_indices();
};

struct Motion {
    Skeleton skeleton;
    double frame_time_s = 0;  ///< seconds per frame
    int frames = 0;
    std::vector<double> values;  ///< frames x skeleton.channel_count(), row-major

    double* frame(int f) { return values.data() + static_cast<std::size_t>(f) * skeleton.channel_count(); }
    const double* frame(int f) const { return values.data() + static_cast<std::size_t>(f) * skeleton.channel_count(); }
};

/// World transform of one joint.
struct JointPose {
    Mat3 rotation;  ///< global rotation
    Vec3 position;  ///< global position, file units
};

/// Forward kinematics of frame `f`: one pass over the joints in parent order.
/// Semantics (docs/bvh.md 2.5): local = Translate(t) * R, where R is
/// the product of the rotation channels in their listed order (intrinsic) and
/// t is OFFSET, or — for a joint with position channels — the channel values
/// replace the OFFSET components they name (assimp and Blender's reading;
/// files this project writes carry OFFSET 0 there, so every reader agrees).
void forward_kinematics(const Motion& motion, int f, std::vector<JointPose>& out);

/// Body side of a joint from its name alone: -1 left, +1 right, 0
/// centre/unknown. Knows "Left" / "Right" anywhere, one-letter words "L"/"R"
/// between '_', ' ', '.', '-' ("L_hip", "hip_l", "hip.L", "Bip01_L_Thigh",
/// "Bip01 R Hand") and camelCase prefixes ("lShldr", "RHipJoint");
/// case-insensitive; a "namespace:" prefix is ignored.
int joint_name_side(const std::string& name);

/// Rest pose (all channels zero, offsets only).
void rest_pose(const Skeleton& skeleton, std::vector<JointPose>& out);

}  // namespace rosemotion

namespace rosemotion {

/// Keeps frames of a motion: the frame-rate throttle of docs/angles.md 5.2
/// over the frame times (fps <= 0: every frame), then frames first..last
/// (1-based, inclusive, over the accepted frames; 0 = open end). The frame
/// time becomes 1/fps when a throttle is given. Throws std::invalid_argument
/// when the range selects nothing.
Motion select_frames(const Motion& motion, double fps, int first, int last);

}  // namespace rosemotion
