// What a hand-tracking sensor gives for one hand in one frame, and a take:
// the raw frames of a recording plus its metadata.
//
// Coordinates: Leap world frame (right-handed, millimetres, +y up, +z toward
// the user; docs/skeleton.md 2). Times: microseconds.
//
// Basis convention (docs/skeleton.md 4.2-4.3): every basis held
// here is in the LEGACY convention, whatever the source: columns are the x, y,
// z axes; z points from the bone's tip toward its base; y to the back of the
// hand; x toward the pinky for both hands. Right-hand bases are therefore
// proper rotations (det +1) and left-hand bases are mirrored (det -1).
// Readers normalise to this convention when a frame is read, decided by the
// hand type, never by the determinant alone.
#pragma once

#include "model/math.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace rosemotion {

enum class HandType : std::uint8_t { Left = 0, Right = 1 };
inline const char* to_string(HandType t) { return t == HandType::Left ? "left" : "right"; }

enum class Finger : std::uint8_t { Thumb = 0, Index, Middle, Ring, Pinky };
enum class BoneKind : std::uint8_t { Metacarpal = 0, Proximal, Intermediate, Distal };

struct Bone {
    Vec3 prev_joint;  ///< end nearer the wrist, mm
    Vec3 next_joint;  ///< end nearer the tip, mm
    double width_mm = 0;
    Mat3 basis;  ///< legacy convention (see file comment)
};

struct Digit {
    Bone bones[4];  ///< metacarpal, proximal, intermediate, distal
    bool extended = false;
};

struct Palm {
    Vec3 position;  ///< mm
    Vec3 stabilized_position;
    Vec3 velocity;   ///< mm/s
    Vec3 normal;     ///< unit, out of the palm
    Vec3 direction;  ///< unit, palm toward fingers
    double width_mm = 0;
};

struct Arm {
    Vec3 elbow;  ///< prev joint, mm
    Vec3 wrist;  ///< next joint, mm
    Mat3 basis;  ///< legacy convention: z points from wrist to elbow
    double width_mm = 0;
};

struct Hand {
    std::int64_t id = 0;
    HandType type = HandType::Right;
    double confidence = 1.0;
    double pinch_strength = 0, grab_strength = 0;
    Palm palm;
    Digit digits[5];          ///< indexed by Finger
    bool has_fingers = true;  ///< false: the source gave no digits for this hand ("no fingers")
    bool has_arm = false;     ///< false: `arm` is meaningless (pre-2.1 services)
    bool filled = false;      ///< made by gap filling (docs/signals.md 4), not measured
    /// The index..pinky metacarpal bases were estimated from the phalanges
    /// (no carpal positions in the source; docs/skeleton.md 6.2). A take
    /// keeps it per hand record, so a replay or live stream of such frames
    /// gives a take that says so.
    bool carpals_estimated = false;
    Arm arm;
};

struct Frame {
    std::int64_t id = 0;
    std::int64_t timestamp_us = 0;  ///< device clock
    std::int64_t host_time_us = 0;  ///< host clock when received (0: unknown)
    double frame_rate = 0;          ///< as reported by the source (0: unknown)
    std::vector<Hand> hands;
};

/// docs/skeleton.md 5: a left hand is solved as its mirror image, with
/// M = diag(-1, 1, 1): positions p' = M p, legacy bases B' = M B. The one
/// definition of that mirror (the track cache and the renderer use it).
inline constexpr Mat3 kMirrorX{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
inline Vec3 mirror_x(Vec3 v) { return kMirrorX * v; }
inline Mat3 mirror_x(const Mat3& b) { return kMirrorX * b; }
/// The mirror image of a whole hand: every position, direction and basis
/// through mirror_x, and the other side's type (a right hand becomes a left
/// one with legacy bases, det -1). Id and scalars are kept.
inline Hand mirror_x(Hand h) {
    h.type = h.type == HandType::Right ? HandType::Left : HandType::Right;
    for (Vec3* p : {&h.arm.elbow, &h.arm.wrist, &h.palm.position, &h.palm.stabilized_position, &h.palm.normal,
                    &h.palm.direction, &h.palm.velocity})
        *p = mirror_x(*p);
    h.arm.basis = mirror_x(h.arm.basis);
    for (auto& d : h.digits)
        for (auto& b : d.bones) {
            b.prev_joint = mirror_x(b.prev_joint);
            b.next_joint = mirror_x(b.next_joint);
            b.basis = mirror_x(b.basis);
        }
    return h;
}

/// Per-take facts about where the data came from and what a reader had to do.
struct TakeInfo {
    std::string format;  ///< e.g. "leapjs-playback 2 (.json.lz)", "BVH"
    std::string source;  ///< file path or device description
    std::string device;  ///< e.g. service version
    double declared_frame_rate = 0;
    std::int64_t declared_frames = -1;
    bool bases_reconstructed = false;  ///< bone bases rebuilt from joint positions
    bool arm_estimated = false;        ///< no arm data in the source
    /// No carpal positions: the index..pinky metacarpal bases are estimated
    /// from the phalanges (docs/skeleton.md 6.2, solve/metacarpals.hpp).
    bool carpals_estimated = false;
    std::vector<std::string> warnings;
};

struct Take {
    TakeInfo info;
    std::vector<Frame> frames;

    /// Duration from first to last frame, seconds.
    double duration_s() const {
        return frames.size() < 2 ? 0.0 : (frames.back().timestamp_us - frames.front().timestamp_us) * 1e-6;
    }
};

}  // namespace rosemotion
