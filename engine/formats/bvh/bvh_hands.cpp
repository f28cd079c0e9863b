// The hands of a body BVH and their mapping onto the 27-node hand
// (bvh_hands.hpp, docs/bvh.md 4.7).
#include "formats/bvh/bvh_hands.hpp"

#include "formats/gltf/gltf.hpp"
#include "model/hand_skeleton.hpp"
#include "solve/metacarpals.hpp"
#include "solve/reconstruct.hpp"
#include "util/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace rosemotion {

namespace {

std::string lower_base(const std::string& name) {
    const std::size_t colon = name.rfind(':');
    std::string s = name.substr(colon == std::string::npos ? 0 : colon + 1);
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

const char* const kDigitNames[5] = {"thumb", "index finger", "middle finger", "ring finger", "little finger"};

bool is_hand_name(const std::string& l) {
    if (l.find("hand") == std::string::npos || l.find("handle") != std::string::npos) return false;
    if (bvh_digit_of(l) >= 0) return false;
    // End stubs: "LeftHandEnd", "R_hand_end_jnt", "hand_l_Nub".
    return !(l.ends_with("end") || l.ends_with("_nub") || l.ends_with("nub") || l.find("_end") != std::string::npos ||
             l.find("end_") != std::string::npos);
}

bool descends_from(const Skeleton& sk, int j, int ancestor) {
    for (int p = sk.joints[static_cast<std::size_t>(j)].parent; p >= 0;
         p = sk.joints[static_cast<std::size_t>(p)].parent)
        if (p == ancestor) return true;
    return false;
}

// One past the last joint of each joint's subtree: joints come in
// parent-before-child (file, depth-first) order, so a subtree is the range
// [j, end[j]) and the searches below stay within it (a file with many hand
// joints costs no more than its size times its depth).
std::vector<std::size_t> subtree_ends(const Skeleton& sk) {
    std::vector<std::size_t> end(sk.joints.size());
    for (std::size_t j = sk.joints.size(); j-- > 0;) {
        end[j] = std::max(end[j], j + 1);
        const int p = sk.joints[j].parent;
        if (p >= 0) end[static_cast<std::size_t>(p)] = std::max(end[static_cast<std::size_t>(p)], end[j]);
    }
    return end;
}

int depth_of(const Skeleton& sk, int j) {
    int d = 0;
    for (int p = sk.joints[static_cast<std::size_t>(j)].parent; p >= 0;
         p = sk.joints[static_cast<std::size_t>(p)].parent)
        ++d;
    return d;
}

// The chain of digit `d` under hand `h`: from its deepest joint up to the
// first joint that is not of the digit, then the deepest joint's end site;
// points that coincide with the previous one (rest pose) dropped.
std::vector<int> digit_chain(const Skeleton& sk, int h, int d, const std::vector<JointPose>& rest,
                             const std::vector<std::size_t>& end) {
    int deepest = -1, best = -1;
    for (std::size_t k = static_cast<std::size_t>(h) + 1; k < end[static_cast<std::size_t>(h)]; ++k) {
        const Joint& j = sk.joints[k];
        if (j.end_site || bvh_digit_of(j.name) != d || !descends_from(sk, static_cast<int>(k), h)) continue;
        const int dep = depth_of(sk, static_cast<int>(k));
        if (dep > best) best = dep, deepest = static_cast<int>(k);
    }
    if (deepest < 0) return {};
    std::vector<int> chain;
    for (int j = deepest; j >= 0 && j != h && !sk.joints[static_cast<std::size_t>(j)].end_site &&
                          bvh_digit_of(sk.joints[static_cast<std::size_t>(j)].name) == d;
         j = sk.joints[static_cast<std::size_t>(j)].parent)
        chain.push_back(j);
    std::reverse(chain.begin(), chain.end());
    for (std::size_t k = static_cast<std::size_t>(deepest) + 1; k < end[static_cast<std::size_t>(deepest)]; ++k)
        if (sk.joints[k].parent == deepest && sk.joints[k].end_site) {
            chain.push_back(static_cast<int>(k));
            break;
        }
    // Coincident points: within 1e-3 of the chain's reach from the wrist.
    double reach = 0;
    for (int j : chain)
        reach = std::max(reach,
                         norm(rest[static_cast<std::size_t>(j)].position - rest[static_cast<std::size_t>(h)].position));
    std::vector<int> kept;
    for (int j : chain)
        if (kept.empty() || norm(rest[static_cast<std::size_t>(j)].position -
                                 rest[static_cast<std::size_t>(kept.back())].position) > 1e-3 * reach)
            kept.push_back(j);
    return kept;
}

std::string why_unmappable(const BvhHandChains& c) {
    // The 27-node hand needs every digit: CMC, MCP, IP and tip of the thumb,
    // MCP, PIP, DIP and tip of each finger (and a carpal base before them
    // where the chains start at a shared hub). Digits with the same reason
    // are named together.
    std::vector<std::pair<std::string, std::string>> reasons;  // reason, digits
    for (int d = 0; d < 5; ++d) {
        const std::size_t n = c.chain[d].size();
        std::string r;
        if (n == 0)
            r = "no joints";
        else if (d > 0 && c.hub && n == 4)
            r = "4 points from a base the fingers share (carpal base, MCP, PIP, tip: no DIP)";
        else if (n < 4)
            r = std::to_string(n) + " of 4 points";
        if (r.empty()) continue;
        auto it = std::find_if(reasons.begin(), reasons.end(), [&](const auto& x) { return x.first == r; });
        if (it == reasons.end())
            reasons.emplace_back(r, kDigitNames[d]);
        else
            it->second += std::string(", ") + kDigitNames[d];
    }
    std::string why;
    for (const auto& [r, digits] : reasons) why += (why.empty() ? "" : "; ") + digits + ": " + r;
    if (why.empty()) return why;
    return why + " (needed: each digit's 3 joints and tip)";
}

}  // namespace

int bvh_digit_of(const std::string& name) {
    const std::string l = lower_base(name);
    if (l.find("thumb") != std::string::npos) return 0;
    if (l.find("index") != std::string::npos) return 1;
    if (l.find("ring") != std::string::npos) return 3;
    if (l.find("pinky") != std::string::npos || l.find("little") != std::string::npos ||
        l.find("pinkie") != std::string::npos)
        return 4;
    // "mid" last: "R_ring_mid_jnt" is the ring finger's middle joint.
    if (l.find("middle") != std::string::npos || l.find("mid") != std::string::npos) return 2;
    // 3ds Max Biped: "Bip01 L Finger0", "Bip01_L_Finger01" (0 thumb .. 4 pinky).
    if (const std::size_t at = l.find("finger");
        at != std::string::npos && at + 6 < l.size() && l[at + 6] >= '0' && l[at + 6] <= '4')
        return l[at + 6] - '0';
    // Xsens MVN: "LeftFirstMC", "RightSecondPP", ... (First = thumb).
    static const char* const ordinals[5] = {"first", "second", "third", "fourth", "fifth"};
    for (int d = 0; d < 5; ++d)
        if (l.find(ordinals[d]) != std::string::npos) return d;
    return -1;
}

int bvh_hand_side_of(const std::string& name) {
    if (const int s = joint_name_side(name); s != 0) return s;
    const std::string l = lower_base(name);  // "lhand", "rhand" (CMU conversions)
    if (l.size() > 1 && l.compare(1, 4, "hand") == 0) return l[0] == 'l' ? -1 : (l[0] == 'r' ? 1 : 0);
    return 0;
}

std::vector<int> BvhHandChains::used(int digit) const {
    const std::vector<int>& c = chain[digit];
    std::size_t want = 4;
    if (digit > 0 && has_metacarpal(digit)) want = 5;
    if (c.size() < want) return c;
    return std::vector<int>(c.end() - static_cast<std::ptrdiff_t>(want), c.end());
}

bool BvhHandChains::has_metacarpal(int digit) const {
    if (digit == 0) return false;
    for (int d = 1; d < 5; ++d)  // all four or none: the estimate places all four bases
        if (chain[d].size() < 5) return false;
    return true;
}

std::vector<BvhHandChains> find_bvh_hands(const Skeleton& sk) {
    std::vector<BvhHandChains> out;
    if (sk.joints.empty()) return out;
    std::vector<JointPose> rest;
    rest_pose(sk, rest);
    const std::vector<std::size_t> end = subtree_ends(sk);
    for (std::size_t h = 0; h < sk.joints.size(); ++h) {
        const Joint& j = sk.joints[h];
        if (j.end_site || !is_hand_name(lower_base(j.name))) continue;
        if (j.parent >= 0 &&
            lower_base(sk.joints[static_cast<std::size_t>(j.parent)].name).find("hand") != std::string::npos)
            continue;
        BvhHandChains c;
        c.joint = static_cast<int>(h);
        c.name = j.name;
        c.side = bvh_hand_side_of(j.name);
        bool seen[5] = {false, false, false, false, false};
        for (std::size_t k = h + 1; k < end[h]; ++k) {
            if (sk.joints[k].end_site || !descends_from(sk, static_cast<int>(k), static_cast<int>(h))) continue;
            const int d = bvh_digit_of(sk.joints[k].name);
            if (d < 0) continue;
            seen[d] = true;
            ++c.finger_joints;
        }
        double reach = 0;
        for (int d = 0; d < 5; ++d) {
            c.digits += seen[d];
            if (seen[d]) c.chain[d] = digit_chain(sk, static_cast<int>(h), d, rest, end);
            for (int p : c.chain[d])
                reach = std::max(reach, norm(rest[static_cast<std::size_t>(p)].position - rest[h].position));
        }
        // A rig whose tip is a joint with an end site beyond it (Mixamo's
        // LeftHandIndex1..4 + End Site) gives 5 points from the knuckle,
        // not from the carpal base: a knuckle lies far from the wrist (more
        // than 2.5 proximal phalanges; a carpal base of Rokoko 0.6, of the
        // Maya rig 1.7), so there the point beyond the tip is dropped, the
        // thumb's too.
        bool beyond_tip = false;
        for (int d = 1; d < 5; ++d) {
            std::vector<int>& ch = c.chain[d];
            if (ch.size() < 5) continue;
            const Vec3 p0 = rest[static_cast<std::size_t>(ch[ch.size() - 5])].position;
            const Vec3 p1 = rest[static_cast<std::size_t>(ch[ch.size() - 4])].position;
            if (norm(p0 - rest[h].position) > 2.5 * norm(p1 - p0)) {
                ch.pop_back();
                beyond_tip = true;
            }
        }
        if (beyond_tip && c.chain[0].size() >= 5) c.chain[0].pop_back();
        // A hub: two finger chains that start at the same point.
        for (int d1 = 1; d1 < 5; ++d1)
            for (int d2 = d1 + 1; d2 < 5; ++d2)
                if (!c.chain[d1].empty() && !c.chain[d2].empty() &&
                    norm(rest[static_cast<std::size_t>(c.chain[d1][0])].position -
                         rest[static_cast<std::size_t>(c.chain[d2][0])].position) <= 1e-3 * reach)
                    c.hub = true;
        // The elbow: the first joint above the hand that is not at the wrist
        // (forearm twist bones can sit there).
        for (int p = j.parent; p >= 0; p = sk.joints[static_cast<std::size_t>(p)].parent)
            if (norm(rest[static_cast<std::size_t>(p)].position - rest[h].position) > std::max(1e-3 * reach, 1e-9)) {
                c.elbow = p;
                break;
            }
        c.unmappable = why_unmappable(c);
        if (c.unmappable.empty() && c.side == 0)
            c.unmappable = "its name does not say which side it is (Left/Right, L_/_l, Bip01 L ...)";
        out.push_back(std::move(c));
    }
    return out;
}

std::string describe_bvh_hands(const Skeleton& sk) {
    for (HandType side : {HandType::Right, HandType::Left}) {
        bool all = true;
        for (const std::string& n : hand_node_names(side)) all = all && sk.find(n) >= 0;
        if (all) return std::string(to_string(side)) + " (27-node hand skeleton)";
    }
    std::string out;
    bool any_mappable = false;
    const std::vector<BvhHandChains> hands = find_bvh_hands(sk);
    constexpr std::size_t kListed = 8;  // a line, not a listing of a pathological file
    for (std::size_t i = 0; i < hands.size() && i < kListed; ++i) {
        const BvhHandChains& c = hands[i];
        out += std::string(out.empty() ? "" : "; ") +
               (c.side < 0   ? "left"
                : c.side > 0 ? "right"
                             : "a") +
               " hand (" + c.name + ") ";
        if (c.digits == 0) {
            out += "without fingers";
            continue;
        }
        out += "with " + std::to_string(c.digits) + (c.digits == 1 ? " finger chain, " : " finger chains, ") +
               std::to_string(c.finger_joints) + (c.finger_joints == 1 ? " finger joint" : " finger joints") + " (";
        bool first = true;
        for (int d = 0; d < 5; ++d) {
            if (c.chain[d].empty()) continue;
            out += std::string(first ? "" : ", ") +
                   (d == 0   ? "thumb"
                    : d == 1 ? "index"
                    : d == 2 ? "middle"
                    : d == 3 ? "ring"
                             : "pinky") +
                   " " + std::to_string(c.chain[d].size());
            first = false;
        }
        out += " points)";
        if (c.unmappable.empty()) {
            any_mappable = true;
            out += std::string(": maps onto the 27-node hand with --hand ") + (c.side < 0 ? "left" : "right") +
                   (c.has_metacarpal(1) ? "" : " (metacarpal bases estimated)");
        } else {
            out += ": cannot be mapped onto the 27-node hand, " + c.unmappable;
        }
    }
    if (hands.size() > kListed) out += "; and " + std::to_string(hands.size() - kListed) + " more hand joints";
    if (out.empty()) return "none (not a hand skeleton, no hand joint)";
    return out + (any_mappable ? " (a body skeleton; without --hand, angle tables give its own joints)"
                               : " (a body skeleton: angle tables give its own joints)");
}

namespace {

// One hand of one frame from the world positions (mm) and rotations of its
// joints; `roll` is the palm x of frame 0 in the frame of the hand's parent.
Hand map_hand(const BvhHandChains& c, const Skeleton& sk, HandType type, const std::vector<Vec3>& P,
              const std::vector<Mat3>& R, Vec3& roll, bool first_frame) {
    Hand h;
    h.id = type == HandType::Right ? 1 : 2;
    h.type = type;
    h.has_fingers = true;
    const Vec3 wrist = P[static_cast<std::size_t>(c.joint)];
    for (int d = 0; d < 5; ++d) {
        const std::vector<int> u = c.used(d);
        Vec3 p[5];
        for (std::size_t k = 0; k < u.size(); ++k) p[k] = P[static_cast<std::size_t>(u[k])];
        Bone* b = h.digits[d].bones;
        if (u.size() == 5) {
            for (int k = 0; k < 4; ++k) b[k].prev_joint = p[k], b[k].next_joint = p[k + 1];
        } else {  // no metacarpal: zero length at the CMC (thumb) or knuckle (fingers)
            b[0].prev_joint = b[0].next_joint = p[0];
            for (int k = 1; k < 4; ++k) b[k].prev_joint = p[k - 1], b[k].next_joint = p[k];
        }
    }
    auto knuckle = [&](int d) { return h.digits[d].bones[1].prev_joint; };
    const Vec3 d = normalized(knuckle(2) - wrist);
    Vec3 across = knuckle(4) - knuckle(1);
    const double width = norm(across);
    across = normalized(across - dot(across, d) * d);  // palm x: toward the pinky
    h.palm.direction = d;
    h.palm.normal = type == HandType::Right ? cross(d, across) : cross(across, d);
    h.palm.position = h.palm.stabilized_position = wrist + 0.5 * (knuckle(2) - wrist);
    h.palm.width_mm = width;
    if (c.elbow >= 0 && norm(P[static_cast<std::size_t>(c.elbow)] - wrist) > 1e-6) {
        h.has_arm = true;
        h.arm.wrist = wrist;
        h.arm.elbow = P[static_cast<std::size_t>(c.elbow)];
        const Vec3 z = normalized(h.arm.elbow - wrist);
        // The forearm's roll: the palm x of frame 0, carried by the rotation
        // of the joint the hand hangs from.
        const int parent = sk.joints[static_cast<std::size_t>(c.joint)].parent;
        const Mat3& Rp = R[static_cast<std::size_t>(parent)];
        if (first_frame) roll = transpose(Rp) * across;
        Vec3 x = Rp * roll;
        x = x - dot(x, z) * z;
        if (!(norm(x) > 1e-6)) x = across - dot(across, z) * z;
        x = normalized(x);
        const Vec3 y = type == HandType::Right ? cross(z, x) : cross(x, z);
        h.arm.basis = Mat3::from_columns(x, y, z);
        h.arm.width_mm = width;
    }
    return h;
}

// Chain joints where the next bone turns back by more than 120 degrees
// from the one before (a file's own flipped pose; reported, not changed).
struct BentBack {
    std::vector<int> joints;
    int frames = 0, first = -1;
};
void note_bent_back(const BvhHandChains& c, const std::vector<Vec3>& P, int f, BentBack& out) {
    bool any = false;
    for (int d = 0; d < 5; ++d) {
        const std::vector<int> u = c.used(d);
        for (std::size_t k = 1; k + 1 < u.size(); ++k) {
            const Vec3 a = P[static_cast<std::size_t>(u[k])] - P[static_cast<std::size_t>(u[k - 1])];
            const Vec3 b = P[static_cast<std::size_t>(u[k + 1])] - P[static_cast<std::size_t>(u[k])];
            if (!(dot(normalized(a), normalized(b)) < -0.5)) continue;
            any = true;
            if (std::find(out.joints.begin(), out.joints.end(), u[k]) == out.joints.end()) out.joints.push_back(u[k]);
        }
    }
    if (!any) return;
    if (out.frames++ == 0) out.first = f;
}

std::string chain_text(const Skeleton& sk, const BvhHandChains& c) {
    std::string s;
    for (int d = 0; d < 5; ++d) {
        s += std::string(d == 0 ? "" : ", ") + kDigitNames[d] + " ";
        const std::vector<int> u = c.used(d);
        for (std::size_t k = 0; k < u.size(); ++k) {
            const Joint& j = sk.joints[static_cast<std::size_t>(u[k])];
            s += (k == 0 ? "" : "/") + (j.end_site ? std::string("end site") : j.name);
        }
    }
    return s;
}

// The hand of each side asked for; InputError when one is missing or cannot be mapped.
std::vector<const BvhHandChains*> choose_hands(const std::vector<BvhHandChains>& hands, const Skeleton& sk,
                                               const std::vector<HandType>& sides, const std::string& file) {
    std::vector<const BvhHandChains*> chosen;
    for (HandType side : sides) {
        const int want = side == HandType::Left ? -1 : 1;
        const BvhHandChains* found = nullptr;
        for (const BvhHandChains& c : hands)
            if (c.side == want) {
                found = &c;
                break;
            }
        if (!found)
            throw InputError(
                file, std::string("no ") + to_string(side) +
                          " hand joint to map onto the 27-node hand skeleton (hands: " + describe_bvh_hands(sk) + ")");
        if (!found->unmappable.empty())
            throw InputError(file, std::string("the ") + to_string(side) + " hand (" + found->name +
                                       ") cannot be mapped onto the 27-node hand skeleton: " + found->unmappable);
        chosen.push_back(found);
    }
    return chosen;
}

// What the take says about the mapping (TakeInfo, docs/bvh.md 4.7).
void describe_mapping(TakeInfo& info, const std::vector<const BvhHandChains*>& chosen,
                      const std::vector<HandType>& sides, const Motion& m, const UnitGuess& g,
                      const std::string& file) {
    const Skeleton& sk = m.skeleton;
    info.source = file;
    info.declared_frames = m.frames;
    info.declared_frame_rate = m.frame_time_s > 0 ? 1.0 / m.frame_time_s : 30.0;
    info.bases_reconstructed = true;
    std::string which;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        const BvhHandChains& c = *chosen[i];
        which += std::string(i == 0 ? "" : " and ") + to_string(sides[i]) + " hand";
        info.warnings.push_back(
            "BVH body skeleton: the " + std::string(to_string(sides[i])) + " hand (" + c.name +
            ") mapped onto the 27-node hand skeleton: wrist " + c.name + ", elbow " +
            (c.elbow >= 0 ? sk.joints[static_cast<std::size_t>(c.elbow)].name : std::string("estimated")) + "; " +
            chain_text(sk, c) + " (docs/bvh.md 4.7)");
        info.carpals_estimated = info.carpals_estimated || !c.has_metacarpal(1);
        info.arm_estimated = info.arm_estimated || c.elbow < 0;
    }
    info.format = "BVH body skeleton (" + which + " mapped onto the 27-node hand)";
    char buf[256];
    std::snprintf(buf, sizeof buf, "BVH lengths taken as %s (%s)%s; joint positions by forward kinematics",
                  g.unit.c_str(), g.reason.c_str(), g.up == UpAxis::Z ? ", turned from Z up to Y up" : "");
    info.warnings.push_back(buf);
    if (!(m.frame_time_s > 0)) info.warnings.push_back("Frame Time is not positive: frames taken 1/30 s apart");
    info.warnings.push_back(
        "bone bases reconstructed from the BVH joint positions by the hinge-axis method (roll about each bone axis "
        "is not observable); the forearm's roll from the rotation of the joint the hand hangs from");
    if (info.carpals_estimated) info.warnings.push_back(kCarpalsEstimatedNote);
    if (info.arm_estimated)
        info.warnings.push_back(
            "no joint above the hand: the arm is estimated (arm basis = identity, elbow 250 mm behind the wrist; "
            "docs/skeleton.md 6.1)");
}

}  // namespace

Take bvh_hand_take(const Motion& m, const std::vector<HandType>& sides, const std::string& file, BvhHandMap* map) {
    const Skeleton& sk = m.skeleton;
    const std::vector<BvhHandChains> hands = find_bvh_hands(sk);
    const std::vector<const BvhHandChains*> chosen = choose_hands(hands, sk, sides, file);
    const UnitGuess g = guess_bvh_frame(m);
    const double mm = g.metres_per_unit * 1000.0;
    const Mat3 axes = up_axis_rotation(g.up);
    const double dt = m.frame_time_s > 0 ? m.frame_time_s : 1.0 / 30.0;
    Take take;
    describe_mapping(take.info, chosen, sides, m, g, file);
    TakeInfo& info = take.info;
    ReconstructHistory history;
    std::vector<Vec3> roll(chosen.size());
    std::vector<BentBack> bent(chosen.size());
    std::vector<JointPose> pose;
    std::vector<Vec3> P(sk.joints.size());
    std::vector<Mat3> R(sk.joints.size());
    take.frames.reserve(static_cast<std::size_t>(m.frames));
    for (int f = 0; f < m.frames; ++f) {
        forward_kinematics(m, f, pose);
        for (std::size_t j = 0; j < pose.size(); ++j) {
            P[j] = axes * pose[j].position * mm;
            R[j] = axes * pose[j].rotation;
        }
        Frame fr;
        fr.id = f;
        fr.timestamp_us = static_cast<std::int64_t>(std::llround(f * dt * 1e6));
        fr.frame_rate = 1.0 / dt;
        for (std::size_t i = 0; i < chosen.size(); ++i) {
            note_bent_back(*chosen[i], P, f, bent[i]);
            Hand h = map_hand(*chosen[i], sk, sides[i], P, R, roll[i], f == 0);
            reconstruct_bone_bases(h, &history);
            if (!chosen[i]->has_metacarpal(1)) {
                // As a recording without carpal positions (leap_recording.cpp):
                // the metacarpals take the palm basis, their bases estimated.
                const Mat3 pb = palm_basis(h);
                for (int d = 1; d < 5; ++d) h.digits[d].bones[0].basis = pb;
                estimate_carpal_bases(h);
            }
            fr.hands.push_back(h);
        }
        take.frames.push_back(std::move(fr));
    }
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        const BentBack& b = bent[i];
        if (b.frames == 0) continue;
        std::string names;
        for (std::size_t k = 0; k < b.joints.size(); ++k)
            names += (k == 0 ? "" : ", ") + sk.joints[static_cast<std::size_t>(b.joints[k])].name;
        info.warnings.push_back("the " + std::string(to_string(sides[i])) + " hand's bones turn back by more than " +
                                "120 degrees at " + names + " in " + std::to_string(b.frames) + " of " +
                                std::to_string(m.frames) + " frames (first: frame " + std::to_string(b.first + 1) +
                                "): that is the file's own pose (its forward kinematics), kept as it is");
    }
    if (map) {
        map->hands.clear();
        for (const BvhHandChains* c : chosen) map->hands.push_back(*c);
        map->mm_per_unit = mm;
        map->unit = g.unit;
        map->z_up = g.up == UpAxis::Z;
    }
    return take;
}

}  // namespace rosemotion
