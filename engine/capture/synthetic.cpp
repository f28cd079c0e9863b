// The synthetic hand and its source (synthetic.hpp).
#include "capture/synthetic.hpp"

#include "capture/capture.hpp"

#include <time.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <stdexcept>

namespace rosemotion::capture {

namespace {

constexpr int kThumb = 0;

// Bone lengths (mm) and metacarpal-base offsets in the hand frame (x toward
// the pinky, y dorsal, z toward the wrist), measured on the first frame of
// the real recording pinch-57fps (Leap service 2.0); the bases are moved
// 20 mm away from the wrist, which Leap places a few cm behind them.
constexpr double kBoneLength[5][4] = {{0, 48.4, 33.0, 22.7},
                                      {71.3, 41.6, 23.4, 16.6},
                                      {67.6, 46.7, 27.5, 18.2},
                                      {60.7, 43.3, 26.8, 18.1},
                                      {56.2, 34.3, 18.9, 16.7}};
constexpr double kBaseOffset[5][3] = {
    {-25.2, -17.8, -7.6}, {-17.4, 1.2, -18.0}, {-5.9, 2.7, -20.8}, {5.9, 1.7, -21.8}, {17.4, -5.6, -19.5}};
constexpr double kBoneWidth[5] = {20.0, 18.0, 17.5, 16.5, 15.0};
constexpr double kPalmOffset[3] = {-3.0, -10.0, -55.0};
constexpr double kForearm_mm = 250.0;
const Vec3 kWristAtRest{0, 190, 60};

std::uint64_t splitmix(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
double uniform(std::uint64_t& s) { return static_cast<double>(splitmix(s) >> 11) * (1.0 / 9007199254740992.0); }

// Rotation by `deg` about the unit axis u (Rodrigues).
Mat3 rot_about(Vec3 u, double deg) {
    double a = deg * kDegToRad, c = std::cos(a), s = std::sin(a), k = 1 - c;
    return Mat3{{{c + u.x * u.x * k, u.x * u.y * k - u.z * s, u.x * u.z * k + u.y * s},
                 {u.y * u.x * k + u.z * s, c + u.y * u.y * k, u.y * u.z * k - u.x * s},
                 {u.z * u.x * k - u.y * s, u.z * u.y * k + u.x * s, c + u.z * u.z * k}}};
}

Mat3 local_rotation(const Vec3& a) { return rot_x_deg(a.x) * rot_y_deg(a.y) * rot_z_deg(a.z); }

// Node of finger f, bone b (thumb bones 1..3, finger bones 0..3).
int node_of(int f, int b) {
    for (int n = 3; n < kHandNodes; ++n)
        if (hand_node_source(n) == f * 4 + b) return n;
    return -1;
}

struct NodeTable {
    int node[5][4];
    NodeTable() {
        for (int f = 0; f < 5; ++f)
            for (int b = 0; b < 4; ++b) node[f][b] = node_of(f, b);
    }
};
const NodeTable kNodes;

// docs/skeleton.md 5: a left hand is the mirror image (model/hand.hpp's
// mirror_x); the synthetic hands' ids are 1 (right) and 2 (left).
Hand mirrored(Hand h) {
    h = mirror_x(std::move(h));
    h.id = h.type == HandType::Left ? 2 : 1;
    return h;
}

double env(double t, double period) { return 0.5 * (1 - std::cos(2 * kPi * t / period)); }

// Anatomical motion of one node: flexion (toward the palm, about the rest
// lateral axis), abduction (about the rest dorsal axis) and twist (about the
// bone axis), degrees.
struct Anat {
    double flex = 0, abd = 0, twist = 0;
};

struct Part {
    SyntheticMotion motion;
    double period;
};
constexpr Part kMix[] = {{SyntheticMotion::OpenToFist, 2.0},
                         {SyntheticMotion::FingerTaps, 1.6},
                         {SyntheticMotion::WristFlexion, 2.0},
                         {SyntheticMotion::Pronation, 3.0},
                         {SyntheticMotion::ThumbOpposition, 2.5}};

double period_of(SyntheticMotion m) {
    for (const Part& p : kMix)
        if (p.motion == m) return p.period;
    if (m == SyntheticMotion::Mix) {
        double s = 0;
        for (const Part& p : kMix) s += p.period;
        return s;
    }
    return 1.0;
}

// One motion at local time t in [0, period): anatomical values per node.
void motion_at(SyntheticMotion m, double t, double k, std::array<Anat, kHandNodes>& out) {
    const double T = period_of(m);
    const double s = env(t, T);
    switch (m) {
        case SyntheticMotion::OpenToFist:
            for (int f = 1; f < 5; ++f) {
                out[kNodes.node[f][0]].flex += (f == 3 ? 5 : f == 4 ? 10 : 0) * s * k;
                out[kNodes.node[f][1]].flex += 75 * s * k;
                out[kNodes.node[f][2]].flex += 80 * s * k;
                out[kNodes.node[f][3]].flex += 55 * s * k;
            }
            out[kNodes.node[kThumb][1]].flex += 20 * s * k;
            out[kNodes.node[kThumb][1]].abd += -15 * s * k;
            out[kNodes.node[kThumb][2]].flex += 35 * s * k;
            out[kNodes.node[kThumb][3]].flex += 45 * s * k;
            break;
        case SyntheticMotion::FingerTaps:
            for (int f = 1; f < 5; ++f) {
                double local = t - (f - 1) * (T / 4);
                double bump = local >= 0 && local < T / 4 ? env(local, T / 4) : 0.0;
                out[kNodes.node[f][1]].flex += 50 * bump * k;
                out[kNodes.node[f][2]].flex += 35 * bump * k;
                out[kNodes.node[f][3]].flex += 20 * bump * k;
            }
            break;
        case SyntheticMotion::WristFlexion:
            out[2].flex += 60 * std::sin(2 * kPi * t / T) * k;
            out[2].abd += 10 * std::sin(4 * kPi * t / T) * k;  // a little radial/ulnar deviation
            break;
        case SyntheticMotion::Pronation:
            out[1].twist += 75 * std::sin(2 * kPi * t / T) * k;
            break;
        case SyntheticMotion::ThumbOpposition:
            out[kNodes.node[kThumb][1]].flex += 40 * s * k;
            out[kNodes.node[kThumb][1]].abd += -45 * s * k;
            out[kNodes.node[kThumb][1]].twist += 30 * s * k;
            out[kNodes.node[kThumb][2]].flex += 30 * s * k;
            out[kNodes.node[kThumb][3]].flex += 30 * s * k;
            out[kNodes.node[4][1]].flex += 30 * s * k;
            out[kNodes.node[3][1]].flex += 15 * s * k;
            break;
        case SyntheticMotion::Mix:
        case SyntheticMotion::Rest:
            break;
    }
}

}  // namespace

std::optional<SyntheticMotion> parse_synthetic_motion(const std::string& s) {
    if (s == "mix" || s.empty()) return SyntheticMotion::Mix;
    if (s == "fist" || s == "open-to-fist") return SyntheticMotion::OpenToFist;
    if (s == "taps" || s == "finger-taps") return SyntheticMotion::FingerTaps;
    if (s == "wrist" || s == "wrist-flexion") return SyntheticMotion::WristFlexion;
    if (s == "pronation" || s == "pronation-supination") return SyntheticMotion::Pronation;
    if (s == "thumb" || s == "thumb-opposition") return SyntheticMotion::ThumbOpposition;
    if (s == "rest") return SyntheticMotion::Rest;
    return std::nullopt;
}

const char* to_string(SyntheticMotion m) {
    switch (m) {
        case SyntheticMotion::Mix:
            return "mix";
        case SyntheticMotion::OpenToFist:
            return "fist";
        case SyntheticMotion::FingerTaps:
            return "taps";
        case SyntheticMotion::WristFlexion:
            return "wrist";
        case SyntheticMotion::Pronation:
            return "pronation";
        case SyntheticMotion::ThumbOpposition:
            return "thumb";
        case SyntheticMotion::Rest:
            return "rest";
    }
    return "?";
}

const char* synthetic_motion_names() {
    return "mix (default), fist (open to fist), taps (finger taps), wrist (flexion/extension), pronation "
           "(pronation/supination), thumb (opposition), rest";
}

SyntheticHand::SyntheticHand(SyntheticMotion motion, std::uint64_t seed) : motion_(motion), seed_(seed) {
    // Segment directions of the AnyBody neutral posture in Leap coordinates
    // (P = K r0, docs/angles.md 4.3): forearm, hand, and each finger's straight,
    // slightly fanned-out line; the lateral axis is the pinky side (+x for a
    // right hand held palm down) made perpendicular to the bone, the thumb
    // rolled about its own axis as Leap's thumb bases are (docs/skeleton.md 4.2).
    const NeutralPose& pose = anybody_neutral_pose(ReferenceMode::AnyBodyHorizontal);
    const Mat3 K{{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};
    const auto& parents = hand_node_parents();
    auto P = [&](int n) { return K * pose.r0_m[n] * 1000.0; };
    auto rest_from = [](Vec3 dir, double roll_deg) {
        Vec3 z = normalized(-dir);
        Vec3 x = normalized(Vec3{1, 0, 0} - z * z.x);
        Mat3 b = Mat3::from_columns(x, cross(z, x), z);
        return roll_deg == 0 ? b : rot_about(z, roll_deg) * b;
    };
    rest_.fill(Mat3::identity());
    for (int n = 1; n < kHandNodes; ++n) {
        if (hand_node_is_end(n)) continue;
        // The child along the segment: the next node of the finger, or for
        // the hand the middle finger's base, for the elbow the hand.
        int child = -1;
        for (int c = n + 1; c < kHandNodes && child < 0; ++c)
            if (parents[static_cast<std::size_t>(c)] == n) child = c;
        if (n == 2) child = kNodes.node[2][0];
        const bool thumb = hand_node_source(n) >= 0 && hand_node_source(n) / 4 == kThumb;
        rest_[n] = rest_from(P(child) - P(n), thumb ? -60.0 : 0.0);
    }
    std::uint64_t s = seed * 0x2545F4914F6CDD1Dull + 1;
    for (double& amp : amplitude_) amp = 0.9 + 0.15 * uniform(s);
    for (int n = 0; n < kHandNodes; ++n) {
        tremor_freq_[n] = 6 + 4 * uniform(s);
        tremor_phase_[n] = 2 * kPi * uniform(s);
    }
    elbow_ = kWristAtRest + kForearm_mm * rest_[1].col(2);
}

double SyntheticHand::period_s() const { return period_of(motion_); }

NodeAngles SyntheticHand::angles(double t) const {
    std::array<Anat, kHandNodes> anat{};
    if (motion_ == SyntheticMotion::Mix) {
        const double cycle = period_of(SyntheticMotion::Mix);
        double local = std::fmod(t, cycle);
        for (std::size_t i = 0; i < std::size(kMix); ++i) {
            if (local < kMix[i].period) {
                motion_at(kMix[i].motion, local, amplitude_[i], anat);
                break;
            }
            local -= kMix[i].period;
        }
    } else if (motion_ != SyntheticMotion::Rest) {
        motion_at(motion_, std::fmod(t, period_of(motion_)), amplitude_[0], anat);
    }
    NodeAngles out{};
    const double ramp = std::min(1.0, t / 0.5);
    for (int n = 1; n < kHandNodes; ++n) {
        if (hand_node_is_end(n)) continue;
        Anat a = anat[n];
        // A little physiological tremor (0.4 deg, 6-10 Hz), ramped in so
        // that the first frame is exactly at rest.
        if (motion_ != SyntheticMotion::Rest)
            a.flex += 0.4 * ramp * std::sin(2 * kPi * tremor_freq_[n] * t + tremor_phase_[n]);
        if (a.flex == 0 && a.abd == 0 && a.twist == 0) continue;
        const Mat3& r = rest_[n];
        // Flexion toward the palm is a negative rotation about the lateral x.
        Mat3 L = rot_about(r.col(0), -a.flex) * rot_about(r.col(1), a.abd) * rot_about(r.col(2), a.twist);
        out[n] = cardan_xyz_from_r(transpose(L));
    }
    return out;
}

Hand SyntheticHand::hand(const NodeAngles& angles, HandType type, double dx_mm) const {
    const auto& parents = hand_node_parents();
    std::array<Mat3, kHandNodes> G, B;
    G[0] = Mat3::identity();
    for (int n = 1; n < kHandNodes; ++n) {
        if (hand_node_is_end(n)) continue;
        G[n] = G[parents[static_cast<std::size_t>(n)]] * local_rotation(angles[n]);
        B[n] = G[n] * rest_[n];
    }
    Hand h;
    h.type = HandType::Right;
    h.id = type == HandType::Right ? 1 : 2;
    h.has_arm = true;
    h.has_fingers = true;
    h.confidence = 1.0;
    const Vec3 E = elbow_ + Vec3{dx_mm, 0, 0};
    const Vec3 W = E - kForearm_mm * B[1].col(2);
    h.arm.elbow = E;
    h.arm.wrist = W;
    h.arm.basis = B[1];
    h.arm.width_mm = 60;
    const Mat3& Bh = B[2];
    h.palm.normal = -Bh.col(1);
    h.palm.direction = -Bh.col(2);
    h.palm.position = W + Bh * Vec3{kPalmOffset[0], kPalmOffset[1], kPalmOffset[2]};
    h.palm.stabilized_position = h.palm.position;
    h.palm.width_mm = 85;
    double curl = 0;
    for (int f = 0; f < 5; ++f) {
        Digit& d = h.digits[f];
        Vec3 p = W + Bh * Vec3{kBaseOffset[f][0], kBaseOffset[f][1], kBaseOffset[f][2]};
        for (int b = 0; b < 4; ++b) {
            Bone& bone = d.bones[b];
            bone.width_mm = kBoneWidth[f];
            if (f == kThumb && b == 0) {  // Leap's zero-length thumb metacarpal
                bone.prev_joint = bone.next_joint = p;
                bone.basis = B[kNodes.node[kThumb][1]];
                continue;
            }
            const Mat3& basis = B[kNodes.node[f][b]];
            bone.basis = basis;
            bone.prev_joint = p;
            p = p - kBoneLength[f][b] * basis.col(2);
            bone.next_joint = p;
        }
        double c = dot(d.bones[1].basis.col(2), d.bones[3].basis.col(2));
        d.extended = c > 0.8;
        if (f > 0) curl += (1 - c) / 2;
    }
    h.grab_strength = std::clamp(curl / 4 * 1.6, 0.0, 1.0);
    h.pinch_strength =
        std::clamp(1 - norm(h.digits[0].bones[3].next_joint - h.digits[1].bones[3].next_joint) / 80, 0.0, 1.0);
    return type == HandType::Left ? mirrored(h) : h;
}

// ---- the source ------------------------------------------------------------------------

SyntheticSource::SyntheticSource(SyntheticOptions options) : options_(options), hand_(options.motion, options.seed) {
    if (!(options.rate_hz > 0) || options.rate_hz > 10000)
        throw std::invalid_argument("synthetic rate must be in (0, 10000] Hz");
}

std::string SyntheticSource::name() const { return std::string("synthetic:") + to_string(options_.motion); }

std::string SyntheticSource::device() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "synthetic %s hand%s, %g Hz, seed %llu, %s",
                  options_.both_hands ? "right and left" : to_string(options_.hand), options_.both_hands ? "s" : "",
                  options_.rate_hz, static_cast<unsigned long long>(options_.seed),
                  options_.realtime ? "real-time" : "as fast as possible");
    return buf;
}

void SyntheticSource::open() {
    next_ = 0;
    start_ns_ = steady_ns();
}

Frame SyntheticSource::frame(std::int64_t k) const {
    Frame f;
    f.id = k + 1;
    f.timestamp_us = std::llround(static_cast<double>(k) * 1e6 / options_.rate_hz);
    f.frame_rate = options_.rate_hz;
    const double t = static_cast<double>(f.timestamp_us) * 1e-6;
    NodeAngles a = hand_.angles(t);
    // Palm velocity by central difference of the palm position (mm/s).
    auto palm_at = [&](double tt) {
        return hand_.hand(hand_.angles(std::max(0.0, tt)), HandType::Right, 0).palm.position;
    };
    const double h = 0.5e-3;
    Vec3 v = (palm_at(t + h) - palm_at(t - h)) / (t >= h ? 2 * h : t + h);
    auto add = [&](HandType type, double dx) {
        Hand hand = hand_.hand(a, HandType::Right, dx);
        hand.palm.velocity = v;
        if (type == HandType::Left) hand = mirrored(hand);
        f.hands.push_back(hand);
    };
    if (options_.both_hands) {
        add(HandType::Right, 110);
        add(HandType::Left, 110);
    } else {
        add(options_.hand, 0);
    }
    return f;
}

PollStatus SyntheticSource::poll(Frame& out, int timeout_ms) {
    if (options_.frames > 0 && next_ >= options_.frames) return PollStatus::Ended;
    if (options_.realtime) {
        const std::int64_t due =
            start_ns_ + static_cast<std::int64_t>(std::llround(static_cast<double>(next_) * 1e9 / options_.rate_hz));
        std::int64_t now = steady_ns();
        if (now < due) {
            const std::int64_t wake =
                std::min<std::int64_t>(due, now + static_cast<std::int64_t>(timeout_ms) * 1000000);
            timespec ts{static_cast<time_t>(wake / 1000000000), static_cast<long>(wake % 1000000000)};
            while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
            if (wake < due) return PollStatus::Timeout;
        }
    }
    out = frame(next_++);
    return PollStatus::Frame;
}

}  // namespace rosemotion::capture
