// Joint angles (docs/pipeline.md 3): the plain double implementation, kept as
// the oracle, and the fast path used everywhere else.
#include "rosemotion/hand_skeleton.hpp"

#include "rosemotion/error.hpp"

#include <cmath>

namespace rosemotion {

namespace {

constexpr double kEps = 1.192092896e-07;

// Non-root, non-end nodes: the joints that get angles.
struct JointList {
    int nodes[kHandNodes];
    int count = 0;
    JointList() {
        for (int n = 1; n < kHandNodes; ++n)
            if (!hand_node_is_end(n)) nodes[count++] = n;
    }
};
const JointList kJoints;

// atan(k/8) for k = 0..8.
struct AtanTable {
    double v[9];
    AtanTable() {
        for (int k = 0; k <= 8; ++k) v[k] = std::atan(k / 8.0);
    }
};
const AtanTable kAtan;

// atan2 with |error| < 1e-14 rad: reduce to t in [0,1], then around the
// nearest k/8 (|u| <= 1/16) where a 5-term series is exact to ~5e-15.
inline double fast_atan2(double y, double x) {
    double ax = std::fabs(x), ay = std::fabs(y);
    double mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
    double t = mx > 0 ? mn / mx : 0.0;
    int k = static_cast<int>(t * 8.0 + 0.5);
    double c = k * 0.125;
    double u = (t - c) / (1.0 + t * c);
    double u2 = u * u;
    double a = kAtan.v[k] +
               u * (1.0 + u2 * (-1.0 / 3 + u2 * (1.0 / 5 + u2 * (-1.0 / 7 + u2 * (1.0 / 9 - u2 * (1.0 / 11))))));
    if (ay > ax) a = kPi / 2 - a;
    if (std::signbit(x)) a = kPi - a;
    return std::copysign(a, y);
}

}  // namespace

Vec3 cardan_xyz_from_r(const Mat3& R) {
    double cy = std::hypot(R[2][2], R[2][1]);
    Vec3 s1, s2;
    if (cy > kEps) {
        s1 = {std::atan2(R[2][1], R[2][2]), std::atan2(-R[2][0], cy), std::atan2(R[1][0], R[0][0])};
        s2 = {std::atan2(-R[2][1], -R[2][2]), std::atan2(-R[2][0], -cy), std::atan2(-R[1][0], -R[0][0])};
    } else {
        s1 = s2 = {0.0, std::atan2(-R[2][0], cy), std::atan2(-R[0][1], R[1][1])};
    }
    s1 = -s1;
    s2 = -s2;
    double n1 = std::fabs(s1.x) + std::fabs(s1.y) + std::fabs(s1.z);
    double n2 = std::fabs(s2.x) + std::fabs(s2.y) + std::fabs(s2.z);
    Vec3 r = n1 > n2 ? s2 : s1;
    return r * kRadToDeg;
}

void solve_angles_reference(const HandTrack& track, const std::array<Mat3, kHandNodes>& A,
                            std::vector<double>& out) {
    const auto& parents = hand_node_parents();
    out.assign(static_cast<std::size_t>(track.frames()) * kHandNodes * 3, 0.0);
    for (int f = 0; f < track.frames(); ++f) {
        const auto& B = track.bases[static_cast<std::size_t>(f)];
        for (int n = 1; n < kHandNodes; ++n) {
            if (hand_node_is_end(n)) continue;
            int p = parents[static_cast<std::size_t>(n)];
            Mat3 mj = A[n] * transpose(B[n]);
            Mat3 mp = p == 0 ? Mat3::identity() : A[p] * transpose(B[p]);
            Vec3 a = cardan_xyz_from_r(mj * transpose(mp));
            double* o = out.data() + (static_cast<std::size_t>(f) * kHandNodes + n) * 3;
            o[0] = a.x;
            o[1] = a.y;
            o[2] = a.z;
        }
    }
}

void solve_angles(const HandTrack& track, const std::array<Mat3, kHandNodes>& A, std::vector<double>& out) {
    const auto& parents = hand_node_parents();
    const std::size_t frames = static_cast<std::size_t>(track.frames());
    out.assign(frames * kHandNodes * 3, 0.0);
    // M_n = A_n * B_n^T for every node with a basis; row-major 9 doubles.
    alignas(64) double M[kHandNodes][9];
    for (int i = 0; i < 9; ++i) M[0][i] = (i % 4 == 0) ? 1.0 : 0.0;
    for (std::size_t f = 0; f < frames; ++f) {
        const Mat3* B = track.bases[f].data();
        for (int j = 0; j < kJoints.count; ++j) {
            int n = kJoints.nodes[j];
            const double(*a)[3] = A[n].m;
            const double(*b)[3] = B[n].m;
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    M[n][r * 3 + c] = a[r][0] * b[c][0] + a[r][1] * b[c][1] + a[r][2] * b[c][2];
        }
        double* o = out.data() + f * kHandNodes * 3;
        for (int j = 0; j < kJoints.count; ++j) {
            int n = kJoints.nodes[j];
            const double* mj = M[n];
            const double* mp = M[parents[static_cast<std::size_t>(n)]];
            // R[a][b] = row a of M_j . row b of M_p
            auto R = [&](int ra, int rb) {
                return mj[ra * 3] * mp[rb * 3] + mj[ra * 3 + 1] * mp[rb * 3 + 1] + mj[ra * 3 + 2] * mp[rb * 3 + 2];
            };
            double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
            double cy = std::sqrt(r22 * r22 + r21 * r21);
            double ax, ay, az;
            ay = fast_atan2(-r20, cy);
            if (cy > kEps) {
                ax = fast_atan2(r21, r22);
                az = fast_atan2(R(1, 0), R(0, 0));
                // The second solution is the first shifted by pi: compare L1 norms.
                double bx = ax - std::copysign(kPi, ax);
                double by = std::copysign(kPi, ay) - ay;
                double bz = az - std::copysign(kPi, az);
                double n1 = std::fabs(ax) + std::fabs(ay) + std::fabs(az);
                double n2 = std::fabs(bx) + std::fabs(by) + std::fabs(bz);
                if (n1 > n2) {
                    ax = bx;
                    ay = by;
                    az = bz;
                }
            } else {
                ax = 0.0;
                az = fast_atan2(-R(0, 1), R(1, 1));
            }
            double* oj = o + n * 3;
            oj[0] = -ax * kRadToDeg;
            oj[1] = -ay * kRadToDeg;
            oj[2] = -az * kRadToDeg;
        }
    }
}

namespace {

Skeleton hand_skeleton(const HandTrack& track, ReferenceMode mode) {
    const auto& names = hand_node_names(track.side);
    const auto& parents = hand_node_parents();
    const auto& pos = track.positions.front();
    Skeleton sk;
    sk.joints.resize(kHandNodes);
    for (int n = 0; n < kHandNodes; ++n) {
        Joint& j = sk.joints[static_cast<std::size_t>(n)];
        j.name = names[static_cast<std::size_t>(n)];
        j.parent = parents[static_cast<std::size_t>(n)];
        j.end_site = hand_node_is_end(n);
        j.offset = n == 0 ? Vec3{} : pos[n] - pos[j.parent];
    }
    if (mode != ReferenceMode::FirstFrame) {
        static const Mat3 K{{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};
        const NeutralPose& pose = anybody_neutral_pose(mode);
        std::array<Vec3, kHandNodes> P;
        P[0] = {};
        for (int n = 1; n < kHandNodes; ++n) P[n] = K * pose.r0_m[n] * 1000.0;
        for (int n = 1; n < kHandNodes; ++n) {
            Joint& j = sk.joints[static_cast<std::size_t>(n)];
            j.offset = normalized(P[n] - P[j.parent]) * norm(j.offset);
        }
    }
    return sk;
}

}  // namespace

SolveResult solve(const Take& take, const SolveOptions& options) {
    SolveResult r;
    r.track = extract_hand_track(take, options);
    auto A = reference_bases(r.track, options.reference);
    solve_angles(r.track, A, r.angles_deg);
    r.skeleton = hand_skeleton(r.track, options.reference);
    const std::int64_t t0 = r.track.timestamps_us.front();
    r.times_s.reserve(static_cast<std::size_t>(r.track.frames()));
    for (auto ts : r.track.timestamps_us) r.times_s.push_back((ts - t0) * 1e-6);
    if (options.fps > 0) {
        r.fps = options.fps;
    } else if (r.track.frames() > 1) {
        r.fps = (r.track.frames() - 1) / ((r.track.timestamps_us.back() - t0) * 1e-6);
    } else {
        r.fps = take.info.declared_frame_rate > 0 ? take.info.declared_frame_rate : 60.0;
    }
    return r;
}

Motion to_motion(const SolveResult& result, BvhChannels channels) {
    using C = Channel;
    Motion m;
    m.skeleton = result.skeleton;
    const std::vector<C> rot = {C::Xrotation, C::Yrotation, C::Zrotation};
    const std::vector<C> six = {C::Xposition, C::Yposition, C::Zposition, C::Xrotation, C::Yrotation, C::Zrotation};
    const bool pos_mode = channels == BvhChannels::Position;
    for (auto& j : m.skeleton.joints) {
        if (j.parent < 0) {
            j.channels = six;
            j.offset = {};
        } else if (pos_mode) {
            // Positions carry the bone; nubs become joints so tips are exact.
            j.channels = six;
            j.end_site = false;
            j.offset = {};
        } else if (!j.end_site) {
            j.channels = rot;
        }
    }
    if (pos_mode) {
        // Every former end site gets a zero-length End Site of its own.
        Skeleton sk;
        std::vector<int> new_index(m.skeleton.joints.size());
        for (std::size_t i = 0; i < m.skeleton.joints.size(); ++i) {
            Joint j = m.skeleton.joints[i];
            if (j.parent >= 0) j.parent = new_index[static_cast<std::size_t>(j.parent)];
            new_index[i] = static_cast<int>(sk.joints.size());
            sk.joints.push_back(j);
            if (hand_node_is_end(static_cast<int>(i))) {
                Joint e;
                e.name = j.name + "_End";
                e.parent = new_index[i];
                e.end_site = true;
                sk.joints.push_back(e);
            }
        }
        m.skeleton = std::move(sk);
    }
    m.skeleton.assign_channel_indices();
    const int frames = result.frames();
    const int nch = m.skeleton.channel_count();
    m.frames = frames;
    m.frame_time_s = result.fps > 0 ? 1.0 / result.fps : 1.0 / 60.0;
    m.values.assign(static_cast<std::size_t>(frames) * nch, 0.0);
    const auto& parents = hand_node_parents();
    // Map hand node -> joint index in the motion skeleton.
    std::array<int, kHandNodes> idx{};
    for (int n = 0, k = 0; n < kHandNodes; ++n, ++k) {
        while (m.skeleton.joints[static_cast<std::size_t>(k)].name != result.skeleton.joints[static_cast<std::size_t>(n)].name) ++k;
        idx[n] = k;
    }
    std::array<Mat3, kHandNodes> global;
    for (int f = 0; f < frames; ++f) {
        double* row = m.frame(f);
        const auto& P = result.track.positions[static_cast<std::size_t>(f)];
        for (int n = 0; n < kHandNodes; ++n) {
            const Joint& j = m.skeleton.joints[static_cast<std::size_t>(idx[n])];
            if (j.channels.empty()) continue;
            const double* a = result.angles(f, n);
            double* v = row + j.first_channel;
            int rot0 = static_cast<int>(j.channels.size()) - 3;
            v[rot0] = a[0];
            v[rot0 + 1] = a[1];
            v[rot0 + 2] = a[2];
            Mat3 local = rot_x_deg(a[0]) * rot_y_deg(a[1]) * rot_z_deg(a[2]);
            int p = parents[static_cast<std::size_t>(n)];
            global[n] = p < 0 ? local : global[p] * local;
            if (pos_mode && p >= 0) {
                Vec3 t = transpose(global[p]) * (P[n] - P[p]);
                v[0] = t.x;
                v[1] = t.y;
                v[2] = t.z;
            }
        }
    }
    return m;
}

}  // namespace rosemotion
