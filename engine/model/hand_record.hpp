// The packed, float32 form of a frame header and a hand: the records of the
// .take file (docs/take-format.md) and the compact storage of a FrameStore
// (model/frame_store.hpp). Positions, vectors and scalars are float32 (mm,
// mm/s, 0..1); bases are unit quaternions (x, y, z, w) of the proper
// rotation, with one bit per basis saying that its x axis was negated
// (left-hand bases in the legacy convention, hand.hpp). A hand takes 836
// bytes, a frame header 32.
#pragma once

#include "model/hand.hpp"

#include <cstdint>

namespace rosemotion {

constexpr int kTakeMaxHands = 4;  ///< hands per frame record

#pragma pack(push, 1)
/// One frame's fixed part; `hand_count` TakeHandRecords follow it.
struct TakeFrameRecord {
    std::int64_t id;
    std::int64_t timestamp_us;  ///< device clock
    std::int64_t host_time_us;  ///< host wall clock (Unix epoch) when received
    float frame_rate;           ///< as reported by the source
    std::uint8_t hand_count;
    std::uint8_t flags;  ///< reserved, 0
    std::uint16_t reserved;
};

struct TakeDigitRecord {
    float joints[5][3];     ///< metacarpal base, MCP, PIP, DIP, tip (bone b: joints b -> b+1)
    float widths[4];        ///< per bone, mm
    float rotations[4][4];  ///< per bone: unit quaternion x, y, z, w
};

struct TakeHandRecord {
    std::int64_t id;
    std::uint8_t type;      ///< HandType
    std::uint8_t flags;     ///< bit 0 has_fingers, bit 1 has_arm, bit 2 bones not contiguous,
                            ///< bit 3 filled (gap filling, docs/signals.md 4),
                            ///< bit 4 carpal bases estimated (docs/skeleton.md 6.2)
    std::uint8_t extended;  ///< bit f: digit f extended
    std::uint8_t reserved;
    std::uint32_t mirrored;  ///< bit f*4+b (bones), bit 20 (arm): x axis negated after the rotation
    float confidence, pinch_strength, grab_strength;
    float palm_position[3], palm_stabilized[3], palm_velocity[3], palm_normal[3], palm_direction[3];
    float palm_width;
    float elbow[3], wrist[3];
    float arm_rotation[4];
    float arm_width;
    TakeDigitRecord digits[5];
};
#pragma pack(pop)
static_assert(sizeof(TakeFrameRecord) == 32, "take frame record layout");
static_assert(sizeof(TakeDigitRecord) == 140, "take digit record layout");
static_assert(sizeof(TakeHandRecord) == 836, "take hand record layout");

/// Packs a hand (storage precision: float32, bases as quaternions).
/// Returns false if the bones of a digit were not contiguous (next_joint of
/// bone b != prev_joint of bone b+1); the prev joints are kept then.
bool encode_hand(const Hand& hand, TakeHandRecord& out);
Hand decode_hand(const TakeHandRecord& rec);
/// Header of a frame; at most kTakeMaxHands hands are counted.
TakeFrameRecord encode_frame_header(const Frame& frame);

/// The frame a packed header and its `header.hand_count` hand records hold.
Frame decode_frame(const TakeFrameRecord& header, const TakeHandRecord* hands);

}  // namespace rosemotion
