// Packing of frames and hands into the float32 records (hand_record.hpp).
#include "model/hand_record.hpp"

#include <algorithm>
#include <cstring>

namespace rosemotion {

namespace {

void put3(float out[3], Vec3 v) {
    out[0] = static_cast<float>(v.x);
    out[1] = static_cast<float>(v.y);
    out[2] = static_cast<float>(v.z);
}
Vec3 get3(const float in[3]) { return {in[0], in[1], in[2]}; }

// Returns whether the basis was mirrored (det < 0): x is negated before the
// quaternion is taken and again after it is turned back into a basis.
bool put_basis(float out[4], Mat3 b) {
    bool mirrored = determinant(b) < 0;
    if (mirrored)
        for (int r = 0; r < 3; ++r) b.m[r][0] = -b.m[r][0];
    double q[4];
    basis_to_quat(b, q);
    for (int i = 0; i < 4; ++i) out[i] = static_cast<float>(q[i]);
    return mirrored;
}
Mat3 get_basis(const float in[4], bool mirrored) { return quat_to_legacy_basis(in[0], in[1], in[2], in[3], mirrored); }

}  // namespace

bool encode_hand(const Hand& h, TakeHandRecord& r) {
    std::memset(&r, 0, sizeof r);
    r.id = h.id;
    r.type = static_cast<std::uint8_t>(h.type);
    r.flags = static_cast<std::uint8_t>((h.has_fingers ? 1 : 0) | (h.has_arm ? 2 : 0) | (h.filled ? 8 : 0) |
                                        (h.carpals_estimated ? 16 : 0));
    r.confidence = static_cast<float>(h.confidence);
    r.pinch_strength = static_cast<float>(h.pinch_strength);
    r.grab_strength = static_cast<float>(h.grab_strength);
    put3(r.palm_position, h.palm.position);
    put3(r.palm_stabilized, h.palm.stabilized_position);
    put3(r.palm_velocity, h.palm.velocity);
    put3(r.palm_normal, h.palm.normal);
    put3(r.palm_direction, h.palm.direction);
    r.palm_width = static_cast<float>(h.palm.width_mm);
    put3(r.elbow, h.arm.elbow);
    put3(r.wrist, h.arm.wrist);
    if (put_basis(r.arm_rotation, h.arm.basis)) r.mirrored |= 1u << 20;
    r.arm_width = static_cast<float>(h.arm.width_mm);
    bool contiguous = true;
    for (int f = 0; f < 5; ++f) {
        const Digit& d = h.digits[f];
        TakeDigitRecord& dr = r.digits[f];
        if (d.extended) r.extended |= static_cast<std::uint8_t>(1u << f);
        for (int b = 0; b < 4; ++b) {
            put3(dr.joints[b], d.bones[b].prev_joint);
            dr.widths[b] = static_cast<float>(d.bones[b].width_mm);
            if (put_basis(dr.rotations[b], d.bones[b].basis)) r.mirrored |= 1u << (f * 4 + b);
            if (b < 3 && !(d.bones[b].next_joint == d.bones[b + 1].prev_joint)) contiguous = false;
        }
        put3(dr.joints[4], d.bones[3].next_joint);
    }
    if (!contiguous) r.flags |= 4;
    return contiguous;
}

Hand decode_hand(const TakeHandRecord& r) {
    Hand h;
    h.id = r.id;
    h.type = r.type == 0 ? HandType::Left : HandType::Right;
    h.has_fingers = (r.flags & 1) != 0;
    h.has_arm = (r.flags & 2) != 0;
    h.filled = (r.flags & 8) != 0;
    h.carpals_estimated = (r.flags & 16) != 0;
    h.confidence = r.confidence;
    h.pinch_strength = r.pinch_strength;
    h.grab_strength = r.grab_strength;
    h.palm.position = get3(r.palm_position);
    h.palm.stabilized_position = get3(r.palm_stabilized);
    h.palm.velocity = get3(r.palm_velocity);
    h.palm.normal = get3(r.palm_normal);
    h.palm.direction = get3(r.palm_direction);
    h.palm.width_mm = r.palm_width;
    h.arm.elbow = get3(r.elbow);
    h.arm.wrist = get3(r.wrist);
    h.arm.basis = get_basis(r.arm_rotation, (r.mirrored >> 20) & 1);
    h.arm.width_mm = r.arm_width;
    for (int f = 0; f < 5; ++f) {
        const TakeDigitRecord& dr = r.digits[f];
        Digit& d = h.digits[f];
        d.extended = (r.extended >> f) & 1;
        for (int b = 0; b < 4; ++b) {
            d.bones[b].prev_joint = get3(dr.joints[b]);
            d.bones[b].next_joint = get3(dr.joints[b + 1]);
            d.bones[b].width_mm = dr.widths[b];
            d.bones[b].basis = get_basis(dr.rotations[b], (r.mirrored >> (f * 4 + b)) & 1);
        }
    }
    return h;
}

TakeFrameRecord encode_frame_header(const Frame& f) {
    TakeFrameRecord r;
    std::memset(&r, 0, sizeof r);
    r.id = f.id;
    r.timestamp_us = f.timestamp_us;
    r.host_time_us = f.host_time_us;
    r.frame_rate = static_cast<float>(f.frame_rate);
    r.hand_count = static_cast<std::uint8_t>(std::min<std::size_t>(f.hands.size(), kTakeMaxHands));
    return r;
}

Frame decode_frame(const TakeFrameRecord& r, const TakeHandRecord* hands) {
    Frame f;
    f.id = r.id;
    f.timestamp_us = r.timestamp_us;
    f.host_time_us = r.host_time_us;
    f.frame_rate = r.frame_rate;
    for (int i = 0; i < r.hand_count; ++i) f.hands.push_back(decode_hand(hands[i]));
    return f;
}

}  // namespace rosemotion
