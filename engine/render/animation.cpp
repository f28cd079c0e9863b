// Figures from takes and BVH motions. Sections: hand figure, take frames,
// BVH skeletons, reference poses.
#include "render/animation.hpp"

#include "util/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace rosemotion::render {

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

double median(std::vector<double> v, double fallback) {
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !(x > 1e-9); }), v.end());
    if (v.empty()) return fallback;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// Node -> part for the 27-node hand: 3..6 thumb, then 5 nodes per finger.
PartColor hand_node_part(int n) {
    if (n <= 2) return PartColor::Palm;
    if (n <= 6) return PartColor::Thumb;
    return static_cast<PartColor>(1 + (n - 7) / 5);
}

std::string short_label(const std::string& name) {
    for (const char* p : {"RightHand", "LeftHand", "Right", "Left"})
        if (name.rfind(p, 0) == 0 && name.size() > std::string(p).size()) return name.substr(std::string(p).size());
    return name;
}

}  // namespace

// ---- hand figure ------------------------------------------------------------------

Figure hand_figure(const std::array<Vec3, kHandNodes>& nodes, HandType side, bool has_arm) {
    const bool has_elbow = has_arm;
    const auto& parents = hand_node_parents();
    const auto& names = hand_node_names(side);
    std::vector<double> lengths;
    for (int n = 3; n < kHandNodes; ++n)
        if (parents[n] >= 3) lengths.push_back(norm(nodes[n] - nodes[parents[n]]));
    const double s = median(lengths, 30.0);
    const double rj = 0.19 * s, rb = 0.135 * s;

    Figure f;
    for (int n = 0; n < kHandNodes; ++n) {
        FigureJoint j;
        j.position = nodes[n];
        j.part = hand_node_part(n);
        j.name = names[n];
        j.label = short_label(names[n]);
        j.radius = hand_node_is_end(n) ? 0.8 * rj : (n == 2 ? 1.1 * rj : rj);
        // Without arm data the wrist is only the mean of the finger bases
        // (docs/skeleton.md 6.1), not a joint worth a sphere.
        j.visible = n >= 3 || (n <= 2 && n >= 1 && has_elbow);
        j.frame = n >= 2;
        if (n == 1) j.radius = 1.4 * rj;
        f.joints.push_back(j);
    }
    auto bone = [&](int a, int b, double ra, double rbb, PartColor part) {
        if (norm(nodes[a] - nodes[b]) < 1e-6) return;
        f.bones.push_back({a, b, ra, rbb, part});
    };
    if (has_elbow) bone(1, 2, 1.5 * rb, 1.25 * rb, PartColor::Palm);
    for (int n = 3; n < kHandNodes; ++n) {
        int p = parents[n];
        if (p == 2) {
            if (has_elbow) bone(2, n, 0.8 * rb, 0.8 * rb, PartColor::Palm);  // wrist to finger bases
        } else
            bone(p, n, rb, hand_node_is_end(n) ? 0.85 * rb : rb, hand_node_part(n));
    }
    // Palm outline: the finger bases and the knuckles (MCP joints), and the
    // thumb's base to the index base, so the palm reads as a surface.
    const int bases[4] = {7, 12, 17, 22};
    for (int i = 0; i + 1 < 4; ++i) {
        bone(bases[i], bases[i + 1], 0.6 * rb, 0.6 * rb, PartColor::Palm);
        bone(bases[i] + 1, bases[i + 1] + 1, 0.6 * rb, 0.6 * rb, PartColor::Palm);
    }
    bone(3, 8, 0.6 * rb, 0.6 * rb, PartColor::Palm);
    return f;
}

// ---- take frames -----------------------------------------------------------------

namespace {}  // namespace

struct Animation::HandCache {
    HandTrack track;
    std::map<int, std::array<Mat3, kHandNodes>> reference;  // by ReferenceMode
};

Animation Animation::from_take(Take take) { return from_store(FrameStore::from_take(std::move(take))); }

Animation Animation::from_clip(std::shared_ptr<const FrameStore> store, std::vector<int> source_frames,
                               std::vector<int> reference_frames) {
    for (const auto* list : {&source_frames, &reference_frames})
        for (int f : *list)
            if (f < 0 || f >= store->frames())
                throw std::out_of_range("source frame " + std::to_string(f) + " outside the take's 0.." +
                                        std::to_string(store->frames() - 1));
    Animation a = from_store(std::move(store));
    if (!reference_frames.empty())
        a.reference_frames_ = std::make_shared<const std::vector<int>>(std::move(reference_frames));
    a.clip_ = std::make_shared<const std::vector<int>>(std::move(source_frames));
    return a;
}

Animation Animation::from_store(std::shared_ptr<const FrameStore> store) {
    Animation a;
    a.source_ = store->info().source;
    a.hand_ = true;
    a.take_ = std::move(store);
    // No track of the whole take: a drawn frame's nodes are computed when it
    // is drawn (the node rule of solve/track_cache.hpp), so `render --frame`
    // of a long take reads positions only. The elbow estimate is held from
    // each side's first frame (docs/skeleton.md 6.1), as in the track cache.
    const FrameStore& st = *a.take_;
    std::array<Vec3, kHandNodes> pos;
    for (HandType side : {HandType::Left, HandType::Right})
        for (int f = 0; f < st.frames(); ++f)
            if (int h = st.find_hand(f, side); h >= 0) {
                hand_node_positions(st, f, h, pos.data());
                a.held_elbow_[static_cast<int>(side)] = pos[1];
                break;
            }
    double lo = 0;
    for (int f = 0; f < st.frames(); ++f)
        for (int h = 0; h < st.hand_count(f); ++h) {
            if (!st.hand_has_fingers(f, h)) continue;
            hand_node_positions(st, f, h, pos.data());  // y does not change with the mirror
            for (int n = 2; n < kHandNodes; ++n) lo = std::min(lo, pos[n].y);
        }
    a.floor_y_ = lo;
    a.hand_cache_ = std::make_shared<std::map<int, std::shared_ptr<HandCache>>>();
    return a;
}

std::array<Vec3, kHandNodes> Animation::hand_nodes_of(int frame, int h) const {
    const HandType side = take_->hand_type(frame, h);
    std::array<Vec3, kHandNodes> pos;
    hand_node_positions(*take_, frame, h, pos.data());
    // The side's first hand of a frame is the track's row: its arm-less
    // elbow is the held one. A second hand of the same side keeps its own.
    if (take_->find_hand(frame, side) == h && !take_->hand_has_arm(frame, h))
        pos[1] = held_elbow_[static_cast<int>(side)];
    if (side == HandType::Left)
        for (auto& v : pos) v = mirror_x(v);
    return pos;
}

void Animation::check_frame(int frame) const {
    if (frame < 0 || frame >= frames())
        throw std::out_of_range("frame index " + std::to_string(frame) + " outside 0.." + std::to_string(frames() - 1));
}

int Animation::frames() const {
    if (clip_) return static_cast<int>(clip_->size());
    return take_ ? take_->frames() : (motion_ ? motion_->frames : 0);
}

double Animation::time_s(int frame) const {
    check_frame(frame);
    if (take_) return (take_->timestamp_us(source_of(frame)) - take_->timestamp_us(source_of(0))) * 1e-6;
    return frame * motion_->frame_time_s;
}

int Animation::nearest_frame(double t) const {
    int n = frames();
    if (n == 0) return 0;
    int lo = 0, hi = n - 1;  // last frame with time <= t
    if (time_s(0) >= t) return 0;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (time_s(mid) <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    if (lo + 1 < n && time_s(lo + 1) - t < t - time_s(lo)) return lo + 1;
    return lo;
}

std::vector<Figure> Animation::figures(int frame) const {
    check_frame(frame);
    frame = source_of(frame);  // a clip: its position -> the source frame
    std::vector<Figure> out;
    if (take_) {
        for (int h = 0; h < take_->hand_count(frame); ++h)
            if (take_->hand_has_fingers(frame, h))
                out.push_back(
                    hand_figure(hand_nodes_of(frame, h), take_->hand_type(frame, h), take_->hand_has_arm(frame, h)));
        return out;
    }
    std::vector<JointPose> pose;
    forward_kinematics(*motion_, frame, pose);
    out.push_back(motion_figure(pose));
    return out;
}

std::optional<Vec3> Animation::joint_position(int frame, const std::string& name) const {
    check_frame(frame);
    frame = source_of(frame);  // a clip: its position -> the source frame
    std::string want = lower(name);
    if (take_) {
        for (int h = 0; h < take_->hand_count(frame); ++h) {
            if (!take_->hand_has_fingers(frame, h)) continue;
            const auto& names = hand_node_names(take_->hand_type(frame, h));
            for (int n = 1; n < kHandNodes; ++n)
                if (lower(names[n]) == want) return hand_nodes_of(frame, h)[n];
        }
        return std::nullopt;
    }
    for (std::size_t j = 0; j < motion_->skeleton.joints.size(); ++j)
        if (lower(motion_->skeleton.joints[j].name) == want) {
            std::vector<JointPose> pose;
            forward_kinematics(*motion_, frame, pose);
            return pose[j].position;
        }
    return std::nullopt;
}

std::vector<std::string> Animation::joint_names() const {
    std::vector<std::string> out;
    if (take_) {
        bool side[2] = {false, false};
        for (int f = 0; f < take_->frames(); ++f)
            for (int h = 0; h < take_->hand_count(f); ++h) side[static_cast<int>(take_->hand_type(f, h))] = true;
        for (HandType t : {HandType::Right, HandType::Left})
            if (side[static_cast<int>(t)])
                for (int n = 1; n < kHandNodes; ++n) out.push_back(hand_node_names(t)[n]);
        return out;
    }
    for (const Joint& j : motion_->skeleton.joints) out.push_back(j.name);
    return out;
}

bool Animation::has_joint(const std::string& name) const {
    std::string want = lower(name);
    for (const std::string& n : joint_names())
        if (lower(n) == want) return true;
    return false;
}

// ---- BVH skeletons ------------------------------------------------------------------

namespace {

PartColor finger_part_of(const std::string& lname) {
    if (lname.find("thumb") != std::string::npos) return PartColor::Thumb;
    if (lname.find("index") != std::string::npos) return PartColor::Index;
    if (lname.find("middle") != std::string::npos || lname.find("mid") != std::string::npos) return PartColor::Middle;
    if (lname.find("ring") != std::string::npos) return PartColor::Ring;
    if (lname.find("pinky") != std::string::npos || lname.find("little") != std::string::npos ||
        lname.find("pinkie") != std::string::npos)
        return PartColor::Pinky;
    return PartColor::Centre;
}

}  // namespace

// Body side from a joint name (docs/README.md, renders): "Left...", "lShldr",
// "L_hip", "l_hip", "hip_L", "hip.L", "Bip01_L_Thigh", "Bip01 R Hand", ...
int body_side_of(const std::string& name) { return joint_name_side(name); }

Animation Animation::from_motion(Motion motion) {
    Animation a;
    a.source_ = "BVH";
    const Skeleton& sk = motion.skeleton;
    for (HandType side : {HandType::Right, HandType::Left}) {
        const auto& names = hand_node_names(side);
        std::vector<int> map(sk.joints.size(), -1);
        int found = 0;
        for (int n = 0; n < kHandNodes; ++n) {
            int j = sk.find(names[n]);
            if (j >= 0) {
                map[static_cast<std::size_t>(j)] = n;
                ++found;
            }
        }
        if (found == kHandNodes) {
            a.hand_ = true;
            a.bvh_side_ = side;
            a.hand_node_of_joint_ = std::move(map);
            break;
        }
    }
    a.motion_ = std::make_shared<const Motion>(std::move(motion));
    double lo = a.hand_ ? 0 : 1e300;
    std::vector<JointPose> pose;
    int step = std::max(1, a.motion_->frames / 2000);  // bounded cost on long files
    for (int f = 0; f < std::max(a.motion_->frames, 1); f += step) {
        if (a.motion_->frames > 0)
            forward_kinematics(*a.motion_, f, pose);
        else
            rest_pose(a.motion_->skeleton, pose);
        for (std::size_t j = 0; j < pose.size(); ++j) {
            if (a.hand_ && a.hand_node_of_joint_[j] < 2) continue;
            lo = std::min(lo, pose[j].position.y);
        }
    }
    a.floor_y_ = lo > 1e299 ? 0 : lo;
    a.hand_cache_ = std::make_shared<std::map<int, std::shared_ptr<HandCache>>>();
    return a;
}

Figure Animation::motion_figure(const std::vector<JointPose>& pose) const {
    const Skeleton& sk = motion_->skeleton;
    if (hand_) {
        std::array<Vec3, kHandNodes> nodes{};
        for (std::size_t j = 0; j < pose.size(); ++j)
            if (hand_node_of_joint_[j] >= 0) nodes[static_cast<std::size_t>(hand_node_of_joint_[j])] = pose[j].position;
        return hand_figure(nodes, bvh_side_, true);
    }
    std::vector<double> lengths;
    for (std::size_t j = 0; j < pose.size(); ++j)
        if (sk.joints[j].parent >= 0)
            lengths.push_back(norm(pose[j].position - pose[static_cast<std::size_t>(sk.joints[j].parent)].position));
    // Joint size from the typical bone, but not below 1 % of the figure's
    // extent: a body with finger bones has a short median bone.
    double s = median(lengths, 1.0);
    Vec3 lo = pose.empty() ? Vec3{} : pose[0].position, hi = lo;
    for (const JointPose& p : pose)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p.position[k]);
            hi[k] = std::max(hi[k], p.position[k]);
        }
    double rj = std::max(0.12 * s, 0.01 * norm(hi - lo)), rb = 0.7 * rj;
    Figure f;
    std::vector<int> side(pose.size(), 0);
    for (std::size_t j = 0; j < pose.size(); ++j) {
        const Joint& jt = sk.joints[j];
        int sd = body_side_of(jt.name);
        if (sd == 0 && jt.parent > 0) sd = side[static_cast<std::size_t>(jt.parent)];
        side[j] = sd;
        FigureJoint fj;
        fj.position = pose[j].position;
        fj.name = jt.name;
        fj.label = jt.name.substr(jt.name.find(':') == std::string::npos ? 0 : jt.name.find(':') + 1);
        PartColor fp = finger_part_of(lower(jt.name));
        fj.part = fp != PartColor::Centre ? fp
                  : sd < 0                ? PartColor::Left
                  : sd > 0                ? PartColor::Right
                                          : PartColor::Centre;
        fj.radius = jt.end_site ? 0.75 * rj : rj;
        f.joints.push_back(fj);
    }
    for (std::size_t j = 0; j < pose.size(); ++j) {
        int p = sk.joints[j].parent;
        if (p < 0) continue;
        if (norm(pose[j].position - pose[static_cast<std::size_t>(p)].position) < 1e-6 * s) continue;
        f.bones.push_back({p, static_cast<int>(j), rb, sk.joints[j].end_site ? 0.7 * rb : rb, f.joints[j].part});
    }
    return f;
}

// ---- reference poses ------------------------------------------------------------------

std::vector<Figure> Animation::reference_figures(int frame, std::optional<ReferenceMode> reference) const {
    check_frame(frame);
    frame = source_of(frame);  // a clip: its position -> the source frame
    std::vector<Figure> out;
    if (motion_) {
        if (reference)
            throw InputError(source_, std::string("--reference ") + to_string(*reference) +
                                          " applies to Leap recordings; a BVH's reference pose is its rest pose "
                                          "(every channel 0)");
        std::vector<JointPose> rest, now;
        rest_pose(motion_->skeleton, rest);
        if (motion_->frames > 0)
            forward_kinematics(*motion_, frame, now);
        else
            now = rest;
        std::size_t anchor = 0;
        if (hand_)
            for (std::size_t j = 0; j < rest.size(); ++j)
                if (hand_node_of_joint_[j] == 2) anchor = j;
        Vec3 shift = now[anchor].position - rest[anchor].position;
        for (auto& p : rest) p.position += shift;
        out.push_back(motion_figure(rest));
        return out;
    }
    ReferenceMode mode = reference.value_or(ReferenceMode::FirstFrame);
    const auto& parents = hand_node_parents();
    for (int hi = 0; hi < take_->hand_count(frame); ++hi) {
        if (!take_->hand_has_fingers(frame, hi)) continue;
        const HandType type = take_->hand_type(frame, hi);
        auto& slot = (*hand_cache_)[static_cast<int>(type)];
        if (!slot) {
            slot = std::make_shared<HandCache>();
            // The first-frame reference is the clip's first accepted frame
            // (no throttle, no range: the first frame holding this hand; of
            // an edit's whole clip, not its in/out range, as convert takes
            // it); its track is that one frame, not the whole take's.
            int first = -1;
            if (reference_frames_)
                for (int f : *reference_frames_)
                    if (first < 0 && take_->has_hand(f, type)) first = f;
            for (int i = 0; i < frames() && first < 0; ++i)
                if (take_->has_hand(source_of(i), type)) first = source_of(i);
            Take one;
            one.info.source = take_->info().source;
            one.frames.push_back(take_->frame(first));
            slot->track = make_hand_track(TrackCache::build(one), type, {0});
        }
        auto it = slot->reference.find(static_cast<int>(mode));
        if (it == slot->reference.end())
            it = slot->reference.emplace(static_cast<int>(mode), reference_bases(slot->track, mode)).first;
        const auto& A = it->second;
        const HandTrack& tr = slot->track;
        const bool left = type == HandType::Left;
        // Work in the track's (mirrored for left hands) frame, then mirror back.
        auto nodes_now = hand_nodes_of(frame, hi);
        std::array<Vec3, kHandNodes> g{};
        g[2] = left ? mirror_x(nodes_now[2]) : nodes_now[2];
        const auto& P0 = tr.positions.front();
        const auto& B0 = tr.bases.front();
        for (int n = 3; n < kHandNodes; ++n) {
            int p = parents[n];
            g[n] = g[p] + A[p] * (transpose(B0[p]) * (P0[n] - P0[p]));
        }
        g[1] = g[2];
        if (left)
            for (auto& v : g) v = mirror_x(v);
        out.push_back(hand_figure(g, type, false));
    }
    return out;
}

}  // namespace rosemotion::render
