// Bone bases from joint positions (docs/skeleton.md 7, hinge-axis method).
//
// Everything is built for a right hand (x lateral toward the pinky, y dorsal,
// z from tip toward base, det +1); a left hand is mirrored first (M =
// diag(-1, 1, 1), docs/skeleton.md 5) and its bases mirrored back at the
// end, B = M B', which is the legacy left convention (x toward the pinky,
// det -1).
//
// Lateral axis per finger: the PIP/DIP joints of the Leap v2 model are pure
// hinges, so proximal, intermediate and distal share one x axis, which is the
// normal of the plane the three bones lie in: unit(u_prox x u_int), or
// unit(u_int x u_dist) when the first pair is too straight to tell. What the
// geometry leaves open is settled by a reference axis of the digit and by the
// previous frame (docs/skeleton.md 7.2):
// - the sign: the one that agrees with the digit's reference axis (the palm's
//   lateral axis for the fingers; for the thumb, whose hinge is nearly
//   perpendicular to that axis, its own axis fixed in the palm frame), or,
//   where that test is too close to call, with the previous frame's hinge;
// - a straight finger: the hinge blends smoothly (smoothstep in the bend's
//   sine) from the measured plane normal to the previous frame's hinge (the
//   reference axis on a first frame), instead of switching at a threshold.
// The metacarpals use the palm's lateral axis, projected perpendicular to the
// bone.

#include "solve/reconstruct.hpp"

#include <algorithm>
#include <cmath>

namespace rosemotion {
namespace {

// Bends whose sine |u_a x u_b| is at least kMinHingeSine (~5.7 degrees) give
// the hinge axis alone; below kMinUsableSine (~0.9 degrees) they count for
// nothing; in between they are blended with the fallback (docs/skeleton.md
// 7.2). The band was chosen on the corpus: wider ones (0.03..0.17) blend
// bends that Leap's v2 model measures exactly and move pinch-57fps's
// rebuilt angles by up to 0.16 degrees; this one keeps them within 0.03.
constexpr double kMinHingeSine = 0.10;
constexpr double kMinUsableSine = 0.015;
// |hinge . reference| below this: the sign is taken from the previous frame.
constexpr double kSignAmbiguous = 0.3;
// Bones shorter than this (mm) have no direction (the thumb metacarpal).
constexpr double kMinBoneLength = 1e-6;
// The thumb's reference axis in the palm frame (palm x toward the pinky,
// dorsal = -normal, palm z = -direction), right-hand form: the median x axis
// of the thumb's proximal, intermediate and distal bones of pinch-57fps
// (Leap v2 bases, 399 bones: x . palm x 0.18, x . dorsal 0.81, x . direction
// 0.55, within 0.05 in every frame; docs/skeleton.md 7.3).
constexpr double kThumbAxis[3] = {0.183, 0.812, -0.553};

// Any unit vector perpendicular to the unit vector z.
Vec3 any_perpendicular(Vec3 z) {
    Vec3 t = std::fabs(z.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    return normalized(t - dot(t, z) * z);
}

// Right-handed basis with z = -u (u: unit bone direction) and x as close as
// possible to `lateral`; `dorsal` breaks the tie when lateral is along the bone.
Mat3 basis_from(Vec3 u, Vec3 lateral, Vec3 dorsal) {
    const Vec3 z = -u;
    Vec3 x = lateral - dot(lateral, z) * z;
    if (norm(x) < 1e-9) {
        // Lateral axis along the bone: take x from the dorsal direction (x = y x z).
        Vec3 y = dorsal - dot(dorsal, z) * z;
        x = norm(y) < 1e-9 ? any_perpendicular(z) : cross(normalized(y), z);
    }
    x = normalized(x);
    const Vec3 y = cross(z, x);
    return Mat3::from_columns(x, y, z);
}

// 0 below lo, 1 above hi, the cubic smoothstep in between.
double smoothstep(double lo, double hi, double v) {
    const double t = std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

// The palm frame of the right-hand form: columns palm x, dorsal, palm z.
struct PalmFrame {
    Vec3 x, y, z;
    Vec3 to_world(Vec3 c) const { return c.x * x + c.y * y + c.z * z; }
    Vec3 to_palm(Vec3 w) const { return {dot(w, x), dot(w, y), dot(w, z)}; }
};

// The hinge axis of one digit (right-hand form, unit) from its bone
// directions u[1..3], the digit's reference axis and, when known, the
// previous frame's hinge.
Vec3 hinge_axis(const Vec3 u[4], Vec3 reference, const Vec3* previous) {
    const Vec3 c1 = cross(u[1], u[2]), c2 = cross(u[2], u[3]);
    const double s1 = norm(c1), s2 = norm(c2);
    auto aligned = [&](Vec3 h) {
        const double r = dot(h, reference);
        if (previous && std::fabs(r) < kSignAmbiguous) return dot(h, *previous) < 0 ? -h : h;
        return r < 0 ? -h : h;
    };
    const double w1 = smoothstep(kMinUsableSine, kMinHingeSine, s1);
    const double w2 = (1 - w1) * smoothstep(kMinUsableSine, kMinHingeSine, s2);
    const Vec3 fallback = previous ? *previous : reference;
    Vec3 h = (1 - w1 - w2) * fallback;
    if (w1 > 0) h += w1 * aligned(c1 / s1);
    if (w2 > 0) h += w2 * aligned(c2 / s2);
    return norm(h) < 1e-9 ? fallback : normalized(h);
}

}  // namespace

Mat3 palm_basis(const Hand& hand) { return palm_basis(hand.palm.normal, hand.palm.direction, hand.type); }

Mat3 palm_basis(Vec3 n, Vec3 d, HandType type) {
    const Vec3 nxd = cross(n, d);
    const Vec3 x = type == HandType::Right ? nxd : -nxd;
    return Mat3::from_columns(x, -n, -d);
}

void reconstruct_bone_bases(Hand& hand, ReconstructHistory* history) {
    const bool left = hand.type == HandType::Left;
    auto P = [&](Vec3 v) { return left ? mirror_x(v) : v; };
    const Vec3 n = P(hand.palm.normal), d = P(hand.palm.direction);
    PalmFrame palm;
    palm.y = normalized(-n);
    palm.x = normalized(cross(n, d));  // pinky side (right-hand form)
    if (norm(palm.x) == 0) {
        // No usable palm frame: fall back to the line from the index to the
        // pinky knuckle.
        palm.x = normalized(P(hand.digits[static_cast<int>(Finger::Pinky)].bones[0].next_joint) -
                            P(hand.digits[static_cast<int>(Finger::Index)].bones[0].next_joint));
    }
    palm.x = norm(palm.x) > 0 ? normalized(palm.x - dot(palm.x, palm.y) * palm.y) : any_perpendicular(palm.y);
    palm.z = cross(palm.x, palm.y);

    ReconstructHistory::Side* past = history ? &history->sides[left ? 0 : 1] : nullptr;
    const bool continues = past && past->valid && past->id == hand.id;

    for (int fi = 0; fi < 5; ++fi) {
        Digit& digit = hand.digits[fi];
        Vec3 u[4];
        bool has_dir[4];
        for (int b = 0; b < 4; ++b) {
            const Vec3 v = P(digit.bones[b].next_joint) - P(digit.bones[b].prev_joint);
            has_dir[b] = norm(v) >= kMinBoneLength;
            u[b] = has_dir[b] ? normalized(v) : Vec3{};
        }
        const bool thumb = fi == static_cast<int>(Finger::Thumb);
        const Vec3 reference =
            thumb ? palm.to_world(normalized(Vec3{kThumbAxis[0], kThumbAxis[1], kThumbAxis[2]})) : palm.x;
        const Vec3 previous = continues ? palm.to_world(past->hinge[fi]) : Vec3{};
        const Vec3 hinge = hinge_axis(u, reference, continues ? &previous : nullptr);
        if (past) past->hinge[fi] = palm.to_palm(hinge);

        Mat3 bases[4];
        for (int b = 0; b < 4; ++b) {
            if (!has_dir[b]) continue;
            bases[b] = basis_from(u[b], b == 0 && !thumb ? palm.x : hinge, palm.y);
        }
        // Zero-length bones take the basis of the next bone with a direction
        // (the previous one for a degenerate distal bone; the palm's if none).
        for (int b = 0; b < 4; ++b) {
            if (has_dir[b]) continue;
            int src = -1;
            for (int k = b + 1; k < 4 && src < 0; ++k)
                if (has_dir[k]) src = k;
            for (int k = b - 1; k >= 0 && src < 0; --k)
                if (has_dir[k]) src = k;
            bases[b] = src >= 0 ? bases[src] : Mat3::from_columns(palm.x, palm.y, palm.z);
        }
        for (int b = 0; b < 4; ++b) digit.bones[b].basis = left ? mirror_x(bases[b]) : bases[b];
    }
    if (past) {
        past->valid = true;
        past->id = hand.id;
    }
}

}  // namespace rosemotion
