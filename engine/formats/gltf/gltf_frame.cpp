// Where a glTF export's lengths and axes come from: the Leap frame, the guess
// of a BVH's unit and up axis, joint names safe for three.js, and the test
// for this project's hand skeleton (gltf.hpp).
#include "formats/gltf/gltf.hpp"

#include "solve/solver.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>

namespace rosemotion {

GltfFrame leap_gltf_frame() { return GltfFrame{0.001, Mat3::identity()}; }

const char* to_string(UpAxis up) { return up == UpAxis::Y ? "y" : "z"; }

Mat3 up_axis_rotation(UpAxis up) {
    if (up == UpAxis::Y) return Mat3::identity();
    return Mat3{{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}};  // rot_x(-90 deg), exact
}

bool is_hand_skeleton(const Skeleton& sk) {
    const auto& parents = hand_node_parents();
    for (HandType side : {HandType::Right, HandType::Left}) {
        const auto& names = hand_node_names(side);
        std::array<int, kHandNodes> idx{};
        bool ok = true;
        for (int n = 0; n < kHandNodes && ok; ++n) {
            idx[static_cast<std::size_t>(n)] = sk.find(names[static_cast<std::size_t>(n)]);
            ok = idx[static_cast<std::size_t>(n)] >= 0;
        }
        for (int n = 0; n < kHandNodes && ok; ++n) {
            const int p = parents[static_cast<std::size_t>(n)];
            ok = sk.joints[static_cast<std::size_t>(idx[static_cast<std::size_t>(n)])].parent ==
                 (p < 0 ? -1 : idx[static_cast<std::size_t>(p)]);
        }
        if (ok) return true;
    }
    return false;
}

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool body_word(const std::string& name) {
    static const char* words[] = {"hip",  "spine", "leg",    "knee",  "foot", "toe",
                                  "head", "neck",  "pelvis", "chest", "thigh"};
    const std::string l = lower(name);
    for (const char* w : words)
        if (l.find(w) != std::string::npos) return true;
    return false;
}

Vec3 extent(const std::vector<JointPose>& poses) {
    Vec3 lo = poses[0].position, hi = poses[0].position;
    for (const JointPose& p : poses)
        for (int i = 0; i < 3; ++i) {
            lo[i] = std::min(lo[i], p.position[i]);
            hi[i] = std::max(hi[i], p.position[i]);
        }
    return hi - lo;
}

double max_component(Vec3 v) { return std::max({v.x, v.y, v.z}); }

}  // namespace

UnitGuess guess_bvh_frame(const Motion& m) {
    UnitGuess g;
    if (m.skeleton.joints.empty()) {
        g.unit = "mm";
        g.reason = "empty skeleton";
        return g;
    }
    if (is_hand_skeleton(m.skeleton)) {
        g.unit = "mm";
        g.reason = "rosemotion hand skeleton (written in mm, Leap frame)";
        return g;
    }
    bool body = false;
    for (const Joint& j : m.skeleton.joints) body = body || body_word(j.name);
    std::vector<JointPose> rest, first;
    rest_pose(m.skeleton, rest);
    double size = max_component(extent(rest));
    if (m.frames > 0) {
        forward_kinematics(m, 0, first);
        size = std::max(size, max_component(extent(first)));
    }
    struct Unit {
        const char* name;
        double metres;
    };
    static const Unit units[] = {{"mm", 0.001}, {"cm", 0.01}, {"in", 0.0254}, {"CMU unit", 0.0254 / 0.45}, {"m", 1.0}};
    const double target = body ? 1.7 : 0.2;
    const Unit* best = &units[0];
    if (size > 0) {
        double best_d = 1e300;
        for (const Unit& u : units) {
            const double d = std::fabs(std::log(size * u.metres / target));
            if (d < best_d) {
                best_d = d;
                best = &u;
            }
        }
    }
    g.metres_per_unit = best->metres;
    g.unit = best->name;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s skeleton %.4g units across -> %.3g m",
                  body ? "body" : "hand (no body joint names)", size, size * best->metres);
    g.reason = buf;
    if (body) {
        // Up: where the head is from the root, in the first frame (else the rest pose).
        const std::vector<JointPose>& pose = m.frames > 0 ? first : rest;
        int root = 0, head = -1;
        for (std::size_t j = 0; j < m.skeleton.joints.size(); ++j)
            if (head < 0 && lower(m.skeleton.joints[j].name).find("head") != std::string::npos)
                head = static_cast<int>(j);
        if (head >= 0) {
            const Vec3 d =
                pose[static_cast<std::size_t>(head)].position - pose[static_cast<std::size_t>(root)].position;
            if (d.z > 0 && d.z > std::fabs(d.y)) {
                g.up = UpAxis::Z;
                g.reason += ", head above the root along +Z: Z up";
            }
        }
    }
    return g;
}

std::vector<std::string> gltf_joint_names(const Skeleton& sk) {
    std::vector<std::string> out;
    std::set<std::string> used;
    for (const Joint& j : sk.joints) {
        std::string s;
        for (char ch : j.name) {
            const unsigned char c = static_cast<unsigned char>(ch);
            const bool bad = c < 0x20 || c == 0x7f || std::isspace(c) || ch == '.' || ch == ':' || ch == '/' ||
                             ch == '[' || ch == ']';
            s += bad ? '_' : ch;
        }
        if (s.empty()) s = "joint";
        std::string name = s;
        for (int k = 2; used.count(name); ++k) name = s + "_" + std::to_string(k);
        used.insert(name);
        out.push_back(name);
    }
    return out;
}

}  // namespace rosemotion
