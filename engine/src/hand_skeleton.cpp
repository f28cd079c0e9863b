// The 27-node hand skeleton, reference poses and hand-track extraction
// (docs/pipeline.md 1, 2, 3 and 7).
#include "rosemotion/hand_skeleton.hpp"

#include "rosemotion/error.hpp"
#include "rosemotion/io_util.hpp"
#include "rosemotion/reconstruct.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <unistd.h>

namespace rosemotion {

namespace {

constexpr const char* kFingerNames[5] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};

std::array<std::string, kHandNodes> make_names(const char* side) {
    std::array<std::string, kHandNodes> n;
    n[0] = "Leap_Root";
    n[1] = std::string(side) + "Elbow";
    n[2] = std::string(side) + "Hand";
    int k = 3;
    for (int f = 0; f < 5; ++f) {
        int first = f == 0 ? 2 : 1;
        for (int i = first; i <= 4; ++i) n[k++] = std::string(side) + "Hand" + kFingerNames[f] + std::to_string(i);
        n[k++] = std::string(side) + "Hand" + kFingerNames[f] + "4_Nub";
    }
    return n;
}

std::array<int, kHandNodes> make_parents() {
    std::array<int, kHandNodes> p{};
    p[0] = -1;
    p[1] = 0;
    p[2] = 1;
    int k = 3;
    for (int f = 0; f < 5; ++f) {
        int count = f == 0 ? 4 : 5;  // thumb: 2,3,4,nub; fingers: 1,2,3,4,nub
        for (int i = 0; i < count; ++i, ++k) p[k] = i == 0 ? 2 : k - 1;
    }
    return p;
}

// Source of each node: -1 root, -2 arm, -3 palm, else finger*4 + bone,
// and for end sites -(100 + finger).
std::array<int, kHandNodes> make_sources() {
    std::array<int, kHandNodes> s{};
    s[0] = -1;
    s[1] = -2;
    s[2] = -3;
    int k = 3;
    for (int f = 0; f < 5; ++f) {
        int first_bone = f == 0 ? 1 : 0;
        for (int b = first_bone; b < 4; ++b) s[k++] = f * 4 + b;
        s[k++] = -(100 + f);
    }
    return s;
}

const std::array<int, kHandNodes> kParents = make_parents();
const std::array<int, kHandNodes> kSources = make_sources();

std::string exe_dir() {
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return {};
    buf[n] = 0;
    return std::filesystem::path(buf).parent_path().string();
}

std::string find_asset(const std::string& file) {
    std::vector<std::string> dirs;
    if (const char* env = std::getenv("ROSEMOTION_ASSETS")) dirs.push_back(env);
    std::string ed = exe_dir();
    if (!ed.empty()) {
        dirs.push_back(ed + "/assets");
        dirs.push_back(ed + "/../assets");
        dirs.push_back(ed + "/../share/rosemotion/assets");
    }
    dirs.push_back(ROSEMOTION_SOURCE_ASSETS);
    for (auto& d : dirs) {
        std::string p = d + "/" + file;
        if (std::filesystem::exists(p)) return p;
    }
    throw std::runtime_error("cannot find the asset " + file + " (looked in $ROSEMOTION_ASSETS, next to the "
                             "executable and in " ROSEMOTION_SOURCE_ASSETS ")");
}

}  // namespace

const std::array<std::string, kHandNodes>& hand_node_names(HandType side) {
    static const auto right = make_names("Right");
    static const auto left = make_names("Left");
    return side == HandType::Left ? left : right;
}
const std::array<int, kHandNodes>& hand_node_parents() { return kParents; }
bool hand_node_is_end(int node) { return kSources[static_cast<std::size_t>(node)] <= -100; }
int hand_node_source(int node) { return kSources[static_cast<std::size_t>(node)]; }

Skeleton hand_skeleton_layout(HandType side) {
    const auto& names = hand_node_names(side);
    const auto& parents = hand_node_parents();
    Skeleton sk;
    sk.joints.resize(kHandNodes);
    for (int n = 0; n < kHandNodes; ++n) {
        Joint& j = sk.joints[static_cast<std::size_t>(n)];
        j.name = names[static_cast<std::size_t>(n)];
        j.parent = parents[static_cast<std::size_t>(n)];
        j.end_site = hand_node_is_end(n);
    }
    return sk;
}

const char* to_string(ReferenceMode m) {
    switch (m) {
        case ReferenceMode::FirstFrame: return "first-frame";
        case ReferenceMode::AnyBodyHorizontal: return "anybody-horizontal";
        case ReferenceMode::AnyBodyVertical: return "anybody-vertical";
    }
    return "?";
}

std::optional<ReferenceMode> parse_reference_mode(const std::string& s) {
    if (s == "first-frame") return ReferenceMode::FirstFrame;
    if (s == "anybody-horizontal" || s == "anybody") return ReferenceMode::AnyBodyHorizontal;
    if (s == "anybody-vertical") return ReferenceMode::AnyBodyVertical;
    return std::nullopt;
}

NeutralPose parse_neutral_pose(const std::string& text, const std::string& file) {
    using json = nlohmann::json;
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::parse_error& e) {
        throw InputError(file, std::string("invalid JSON: ") + e.what());
    }
    NeutralPose pose;
    for (auto& a : pose.axes0) a = Mat3::identity();
    const auto& names = hand_node_names(HandType::Right);
    for (int n = 1; n < kHandNodes; ++n) {
        auto it = doc.find(names[static_cast<std::size_t>(n)]);
        if (it == doc.end()) throw InputError(file, "no entry for " + names[static_cast<std::size_t>(n)]);
        const auto& e = *it;
        try {
            if (e.contains("Axes0")) {
                const auto& a = e["Axes0"];
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) pose.axes0[n].m[r][c] = a.at(r).at(c).get<double>();
            }
            const auto& r0 = e.contains("r0") ? e["r0"] : e.at("r");
            pose.r0_m[n] = {r0.at(0).get<double>(), r0.at(1).get<double>(), r0.at(2).get<double>()};
            pose.present[n] = true;
        } catch (const json::exception& ex) {
            throw InputError(file, names[static_cast<std::size_t>(n)] + ": " + ex.what());
        }
    }
    return pose;
}

const NeutralPose& anybody_neutral_pose(ReferenceMode mode) {
    static std::once_flag once_h, once_v;
    static NeutralPose horizontal, vertical;
    if (mode == ReferenceMode::AnyBodyVertical) {
        std::call_once(once_v, [] {
            std::string p = find_asset("anybody_neutral_vertical.json");
            vertical = parse_neutral_pose(read_file(p), p);
        });
        return vertical;
    }
    std::call_once(once_h, [] {
        std::string p = find_asset("anybody_neutral_horizontal.json");
        horizontal = parse_neutral_pose(read_file(p), p);
    });
    return horizontal;
}

HandTrack extract_hand_track(const Take& take, const SolveOptions& options) {
    HandTrack track;
    track.side = options.hand;
    const std::int64_t min_gap_us =
        options.fps > 0 ? static_cast<std::int64_t>(std::floor(1e6 / options.fps)) : -1;
    std::int64_t last_ts = 0;
    bool any = false;
    int accepted = 0;
    const Mat3 mirror{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    const bool left = options.hand == HandType::Left;
    Vec3 held_elbow;  // pipeline.md 3: estimated elbow held at every frame

    for (std::size_t fi = 0; fi < take.frames.size(); ++fi) {
        const Frame& frame = take.frames[fi];
        const Hand* hand = nullptr;
        for (const Hand& h : frame.hands)
            if (h.type == options.hand && h.has_fingers) {
                hand = &h;
                break;
            }
        if (!hand) continue;
        if (any && min_gap_us >= 0 && !(frame.timestamp_us - last_ts > min_gap_us)) continue;
        any = true;
        last_ts = frame.timestamp_us;
        ++accepted;
        if (options.range_first > 0 && accepted < options.range_first) continue;
        if (options.range_last > 0 && accepted > options.range_last) break;

        auto P = [&](Vec3 v) { return left ? mirror * v : v; };
        auto B = [&](const Mat3& m) { return left ? mirror * m : m; };

        std::array<Mat3, kHandNodes> bases;
        std::array<Vec3, kHandNodes> pos;
        Vec3 wrist, elbow;
        Mat3 arm_basis = Mat3::identity();
        if (hand->has_arm) {
            wrist = P(hand->arm.wrist);
            elbow = P(hand->arm.elbow);
            arm_basis = B(hand->arm.basis);
        } else {
            track.arm_estimated = true;
            Vec3 sum;
            for (int f = 1; f < 5; ++f) sum += hand->digits[f].bones[0].prev_joint;
            wrist = P(sum / 4.0);
            if (track.frames() == 0) held_elbow = wrist - 250.0 * P(hand->palm.direction);
            elbow = held_elbow;
        }
        bases[0] = Mat3::identity();
        pos[0] = {};
        bases[1] = arm_basis;
        pos[1] = elbow;
        bases[2] = B(palm_basis(*hand));
        pos[2] = wrist;
        for (int n = 3; n < kHandNodes; ++n) {
            int s = kSources[static_cast<std::size_t>(n)];
            if (s <= -100) {
                const Bone& distal = hand->digits[-(s + 100)].bones[3];
                bases[n] = Mat3::identity();
                pos[n] = P(distal.next_joint);
            } else {
                const Bone& bone = hand->digits[s / 4].bones[s % 4];
                bases[n] = B(bone.basis);
                pos[n] = P(bone.prev_joint);
            }
        }
        track.timestamps_us.push_back(frame.timestamp_us);
        track.source_frames.push_back(static_cast<int>(fi));
        track.bases.push_back(bases);
        track.positions.push_back(pos);
    }
    if (track.frames() == 0) {
        std::string what = std::string("no frame holds a ") + to_string(options.hand) + " hand with fingers";
        if (options.range_first > 0 && accepted > 0)
            what = "the range starts at frame " + std::to_string(options.range_first) + " but only " +
                   std::to_string(accepted) + " frames were accepted";
        throw InputError(take.info.source, what);
    }
    return track;
}

std::array<Mat3, kHandNodes> reference_bases(const HandTrack& track, ReferenceMode mode) {
    std::array<Mat3, kHandNodes> a;
    if (mode == ReferenceMode::FirstFrame) {
        a = track.bases.front();
        a[0] = Mat3::identity();
        return a;
    }
    static const Mat3 c_elbow{{{-1, 0, 0}, {0, -0.3, 1}, {0, 1, 0.3}}};
    static const Mat3 c_hand{{{-1, -0.2, 0}, {0.2, -0.5, 0.9}, {-0.2, 0.88, 0.5}}};
    static const Mat3 c_thumb{{{0.9497, 0.1712, -0.2624}, {-0.0351, -0.7742, -0.6320}, {-0.3113, 0.6094, -0.7292}}};
    static const Mat3 c_finger{{{0, -1, 0}, {-1, 0, 0}, {0, 0, -1}}};
    const NeutralPose& pose = anybody_neutral_pose(mode);
    for (int n = 0; n < kHandNodes; ++n) {
        int s = kSources[static_cast<std::size_t>(n)];
        const Mat3* c = nullptr;
        if (s == -1 || s <= -100) {
            a[n] = Mat3::identity();
            continue;
        }
        if (s == -2) c = &c_elbow;
        else if (s == -3) c = &c_hand;
        else if (s / 4 == 0) c = &c_thumb;
        else c = &c_finger;
        a[n] = *c * transpose(pose.axes0[n]);
    }
    return a;
}

}  // namespace rosemotion
