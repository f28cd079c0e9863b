// Joint angles (docs/angles.md 2-3): the plain double implementation, kept as
// the oracle, and the fast path used everywhere else.
#include "solve/solver.hpp"

#include "util/error.hpp"
#include "util/io_util.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <thread>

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

void solve_angles_reference(const HandTrack& track, const std::array<Mat3, kHandNodes>& A, std::vector<double>& out) {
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

namespace {

// atan on [0, 1] without tables or branches: fold t > tan(pi/8) onto
// (t - 1) / (t + 1) around pi/4, then an odd series in |u| <= 0.4143 whose
// truncation error is below 1e-11 rad.
inline double atan_unit(double t) {
    const bool fold = t > 0.41421356237309503;
    const double folded = (t - 1.0) / (t + 1.0);
    double u = fold ? folded : t;
    double u2 = u * u;
    double p = 1.0 / 25;
    p = p * u2 - 1.0 / 23;
    p = p * u2 + 1.0 / 21;
    p = p * u2 - 1.0 / 19;
    p = p * u2 + 1.0 / 17;
    p = p * u2 - 1.0 / 15;
    p = p * u2 + 1.0 / 13;
    p = p * u2 - 1.0 / 11;
    p = p * u2 + 1.0 / 9;
    p = p * u2 - 1.0 / 7;
    p = p * u2 + 1.0 / 5;
    p = p * u2 - 1.0 / 3;
    p = p * u2 + 1.0;
    double a = u * p;
    return fold ? a + kPi / 4 : a;
}

inline double vec_atan2(double y, double x) {
    double ax = std::fabs(x), ay = std::fabs(y);
    double mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
    double t = mn / (mx > 0 ? mx : 1.0);
    double a = atan_unit(t);
    a = ay > ax ? kPi / 2 - a : a;
    a = std::copysign(1.0, x) < 0.0 ? kPi - a : a;  // signbit, in a form that vectorises
    return std::copysign(a, y);
}

// Rotation-matrix entries of a block of joints, structure of arrays.
constexpr int kBlockFrames = 64;
constexpr int kMaxJoints = kHandNodes;
struct Block {
    alignas(64) double r00[kBlockFrames * kMaxJoints], r10[kBlockFrames * kMaxJoints], r20[kBlockFrames * kMaxJoints],
        r21[kBlockFrames * kMaxJoints], r22[kBlockFrames * kMaxJoints], r01[kBlockFrames * kMaxJoints],
        r11[kBlockFrames * kMaxJoints];
    alignas(64) double ox[kBlockFrames * kMaxJoints], oy[kBlockFrames * kMaxJoints], oz[kBlockFrames * kMaxJoints];
};

// The Cardan extraction of docs/angles.md 3 over n joints, branch-free so the
// compiler vectorises it; the second solution is the first shifted by pi.
// Always inlined into one wrapper per instruction set below, where it is
// vectorised for that set.
__attribute__((always_inline)) inline void cardan_kernel(const double* __restrict r00, const double* __restrict r10,
                                                         const double* __restrict r20, const double* __restrict r21,
                                                         const double* __restrict r22, const double* __restrict r01,
                                                         const double* __restrict r11, double* __restrict ox,
                                                         double* __restrict oy, double* __restrict oz, int n) {
    for (int i = 0; i < n; ++i) {
        double cy = std::sqrt(r22[i] * r22[i] + r21[i] * r21[i]);
        bool regular = cy > kEps;
        double ay = vec_atan2(-r20[i], cy);
        // Both branches are computed; the selects keep the loop branch-free.
        double ax = vec_atan2(r21[i], r22[i]);
        double zy = regular ? r10[i] : -r01[i];
        double zx = regular ? r00[i] : r11[i];
        double az = vec_atan2(zy, zx);
        ax = regular ? ax : 0.0;
        double bx = ax - std::copysign(kPi, ax);
        double by = std::copysign(kPi, ay) - ay;
        double bz = az - std::copysign(kPi, az);
        double n1 = std::fabs(ax) + std::fabs(ay) + std::fabs(az);
        double n2 = std::fabs(bx) + std::fabs(by) + std::fabs(bz);
        bool second = regular && n1 > n2;
        ox[i] = -(second ? bx : ax) * kRadToDeg;
        oy[i] = -(second ? by : ay) * kRadToDeg;
        oz[i] = -(second ? bz : az) * kRadToDeg;
    }
}

// Run-time choice of AVX-512, AVX2 or baseline. This was target_clones, whose
// ifunc resolver runs during relocation, before ThreadSanitizer's runtime is
// set up (the TSan build crashed before main); the choice is now made at the
// first call, from __builtin_cpu_supports, with the same three kernels.
#define ROSEMOTION_CARDAN_ARGS                                                                    \
    const double* __restrict r00, const double* __restrict r10, const double* __restrict r20,     \
        const double* __restrict r21, const double* __restrict r22, const double* __restrict r01, \
        const double* __restrict r11, double* __restrict ox, double* __restrict oy, double* __restrict oz, int n
__attribute__((target("avx512f"))) void cardan_avx512(ROSEMOTION_CARDAN_ARGS) {
    cardan_kernel(r00, r10, r20, r21, r22, r01, r11, ox, oy, oz, n);
}
__attribute__((target("avx2"))) void cardan_avx2(ROSEMOTION_CARDAN_ARGS) {
    cardan_kernel(r00, r10, r20, r21, r22, r01, r11, ox, oy, oz, n);
}
void cardan_baseline(ROSEMOTION_CARDAN_ARGS) { cardan_kernel(r00, r10, r20, r21, r22, r01, r11, ox, oy, oz, n); }

using CardanFn = void (*)(ROSEMOTION_CARDAN_ARGS);
CardanFn pick_cardan() {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return cardan_avx512;
    if (__builtin_cpu_supports("avx2")) return cardan_avx2;
    return cardan_baseline;
}

void cardan_block(ROSEMOTION_CARDAN_ARGS) {
    static const CardanFn chosen = pick_cardan();  // thread-safe, once
    chosen(r00, r10, r20, r21, r22, r01, r11, ox, oy, oz, n);
}
#undef ROSEMOTION_CARDAN_ARGS

}  // namespace

namespace {

// M_n = A_n B_n^T of every node (M_0 = identity) and the seven entries of
// R = M_j M_p^T the extraction reads, for a block of frames in structure-of-
// arrays form (frame index innermost), so the products vectorise across
// frames. The sums are written in the order of the scalar oracle and are
// compiled without FMA (AVX2 or baseline only: GCC contracts a*b+c into an
// FMA under AVX-512), so every value is bit for bit the scalar one.
struct MatBlock {
    alignas(64) double b[kHandNodes * 9][kBlockFrames];  // B_n entry (r, c) at [n * 9 + r * 3 + c]
    alignas(64) double m[kHandNodes * 9][kBlockFrames];  // M_n likewise
};

__attribute__((always_inline)) inline void products_kernel(const double* __restrict A, MatBlock& __restrict mb,
                                                           Block& __restrict out) {
    const auto& parents = hand_node_parents();
    for (int j = 0; j < kJoints.count; ++j) {
        const int n = kJoints.nodes[j];
        for (int r = 0; r < 3; ++r) {
            const double a0 = A[n * 9 + r * 3], a1 = A[n * 9 + r * 3 + 1], a2 = A[n * 9 + r * 3 + 2];
            for (int c = 0; c < 3; ++c) {
                const double* __restrict b0 = mb.b[n * 9 + c * 3];
                const double* __restrict b1 = mb.b[n * 9 + c * 3 + 1];
                const double* __restrict b2 = mb.b[n * 9 + c * 3 + 2];
                double* __restrict m = mb.m[n * 9 + r * 3 + c];
                for (int f = 0; f < kBlockFrames; ++f) m[f] = a0 * b0[f] + a1 * b1[f] + a2 * b2[f];
            }
        }
    }
    for (int j = 0; j < kJoints.count; ++j) {
        const int n = kJoints.nodes[j];
        const int p = parents[static_cast<std::size_t>(n)];
        // R[ra][rb] = row ra of M_j . row rb of M_p
        auto R = [&](double* __restrict o, int ra, int rb) {
            const double* __restrict j0 = mb.m[n * 9 + ra * 3];
            const double* __restrict j1 = mb.m[n * 9 + ra * 3 + 1];
            const double* __restrict j2 = mb.m[n * 9 + ra * 3 + 2];
            const double* __restrict p0 = mb.m[p * 9 + rb * 3];
            const double* __restrict p1 = mb.m[p * 9 + rb * 3 + 1];
            const double* __restrict p2 = mb.m[p * 9 + rb * 3 + 2];
            for (int f = 0; f < kBlockFrames; ++f) o[f] = j0[f] * p0[f] + j1[f] * p1[f] + j2[f] * p2[f];
        };
        const int i = j * kBlockFrames;
        R(out.r00 + i, 0, 0);
        R(out.r10 + i, 1, 0);
        R(out.r20 + i, 2, 0);
        R(out.r21 + i, 2, 1);
        R(out.r22 + i, 2, 2);
        R(out.r01 + i, 0, 1);
        R(out.r11 + i, 1, 1);
    }
}

__attribute__((target("avx2"))) void products_avx2(const double* A, MatBlock& mb, Block& out) {
    products_kernel(A, mb, out);
}
void products_baseline(const double* A, MatBlock& mb, Block& out) { products_kernel(A, mb, out); }

void products_block(const double* A, MatBlock& mb, Block& out) {
    static const bool avx2 = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") != 0;
    }();
    if (avx2)
        products_avx2(A, mb, out);
    else
        products_baseline(A, mb, out);
}

}  // namespace

namespace {

// The angles of accepted frames [begin, end) into `out` (the whole result's
// array), with its own scratch blocks: one thread's share.
void solve_angles_range(const HandTrack& track, const double* a, std::size_t begin, std::size_t end, double* out,
                        Block& b, MatBlock& mb) {
    for (int e = 0; e < 9; ++e)
        for (int f = 0; f < kBlockFrames; ++f) mb.m[e][f] = (e % 4 == 0) ? 1.0 : 0.0;  // M_0 = identity
    const int nj = kJoints.count;
    for (std::size_t f0 = begin; f0 < end; f0 += kBlockFrames) {
        const int nf = static_cast<int>(std::min<std::size_t>(kBlockFrames, end - f0));
        for (int bf = 0; bf < nf; ++bf) {
            Mat3 B[kHandNodes];  // decoded (a referenced cache) or copied: the 27 bases of the frame
            track.bases.copy(f0 + static_cast<std::size_t>(bf), B);
            for (int j = 0; j < nj; ++j) {
                const int n = kJoints.nodes[j];
                const double* bn = &B[n].m[0][0];
                for (int e = 0; e < 9; ++e) mb.b[n * 9 + e][bf] = bn[e];
            }
        }
        // Frames past nf (a last short block) hold earlier values: finite, not written out.
        products_block(a, mb, b);
        cardan_block(b.r00, b.r10, b.r20, b.r21, b.r22, b.r01, b.r11, b.ox, b.oy, b.oz, nj * kBlockFrames);
        for (int bf = 0; bf < nf; ++bf) {
            double* o = out + (f0 + static_cast<std::size_t>(bf)) * kHandNodes * 3;
            for (int j = 0; j < nj; ++j) {
                const int i = j * kBlockFrames + bf;
                double* oj = o + kJoints.nodes[j] * 3;
                oj[0] = b.ox[i];
                oj[1] = b.oy[i];
                oj[2] = b.oz[i];
            }
        }
    }
}

}  // namespace

void solve_angles(const HandTrack& track, const std::array<Mat3, kHandNodes>& A, std::vector<double>& out,
                  int threads) {
    const std::size_t frames = static_cast<std::size_t>(track.frames());
    const std::size_t values = frames * kHandNodes * 3;
    if (out.capacity() < values) {
        // A fresh array of tens of MB: huge pages before its first touch
        // (4 kB page faults cost more than the angles, util/io_util.hpp).
        std::vector<double>().swap(out);
        out.reserve(values);
        advise_huge_pages(out.data(), values * sizeof(double));
    }
    out.assign(values, 0.0);
    alignas(64) double a[kHandNodes * 9];
    for (int n = 0; n < kHandNodes; ++n)
        for (int e = 0; e < 9; ++e) a[n * 9 + e] = A[static_cast<std::size_t>(n)].m[e / 3][e % 3];
    // A second thread only for long tracks (it costs ~0.1 ms to start); the
    // halves are disjoint, so the result does not depend on the split.
    constexpr std::size_t kMinFramesPerThread = 8192;
    const bool two = threads > 1 && frames >= 2 * kMinFramesPerThread;
    const std::size_t mid = two ? frames / 2 / kBlockFrames * kBlockFrames : frames;
    auto blocks = std::make_unique<Block[]>(two ? 2 : 1);
    auto mats = std::make_unique<MatBlock[]>(two ? 2 : 1);
    std::thread second;
    if (two) second = std::thread([&] { solve_angles_range(track, a, mid, frames, out.data(), blocks[1], mats[1]); });
    solve_angles_range(track, a, 0, mid, out.data(), blocks[0], mats[0]);
    if (second.joinable()) second.join();
}

namespace {

Skeleton hand_skeleton(const HandTrack& track, ReferenceMode mode) {
    const auto pos = track.positions.anchor();  // the first accepted frame (docs/angles.md 5.3)
    Skeleton sk = hand_skeleton_layout(track.side);
    for (int n = 1; n < kHandNodes; ++n) {
        Joint& j = sk.joints[static_cast<std::size_t>(n)];
        j.offset = pos[n] - pos[j.parent];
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
    auto cache = TrackCache::build(take);
    return solve(*cache, all_source_frames(cache->frames()), options);
}

SolveResult solve(const TrackCache& cache, std::span<const int> source_frames, const SolveOptions& options) {
    SolveResult r;
    r.track = select_track(cache, source_frames, options);
    auto A = reference_bases(r.track, options.reference);
    solve_angles(r.track, A, r.angles_deg, std::thread::hardware_concurrency() > 1 ? 2 : 1);
    r.skeleton = hand_skeleton(r.track, options.reference);
    const std::int64_t t0 = r.track.timestamps_us.front();
    r.times_s.reserve(static_cast<std::size_t>(r.track.frames()));
    for (auto ts : r.track.timestamps_us) r.times_s.push_back((ts - t0) * 1e-6);
    if (options.fps > 0) {
        r.fps = options.fps;
    } else if (r.track.frames() > 1) {
        r.fps = (r.track.frames() - 1) / ((r.track.timestamps_us.back() - t0) * 1e-6);
    } else {
        r.fps = cache.declared_frame_rate() > 0 ? cache.declared_frame_rate() : 60.0;
    }
    return r;
}

namespace {

// Hand node -> joint index in the motion skeleton of to_motion.
std::array<int, kHandNodes> motion_joint_of_node(const SolveResult& result, const Motion& m) {
    std::array<int, kHandNodes> idx{};
    for (int n = 0, k = 0; n < kHandNodes; ++n, ++k) {
        while (m.skeleton.joints[static_cast<std::size_t>(k)].name !=
               result.skeleton.joints[static_cast<std::size_t>(n)].name)
            ++k;
        idx[n] = k;
    }
    return idx;
}

// The channel values of frame f into `row` (channel_count values). In
// position mode, `end_offsets` (frame 0 only) receives the tips' End Site
// offsets: 1 mm on along the distal bone. All-zero OFFSETs leave assimp's
// stand-in skeleton mesh empty, and its validation then rejects the file.
void motion_frame(const SolveResult& result, const Motion& m, const std::array<int, kHandNodes>& idx, bool pos_mode,
                  int f, double* row, Skeleton* end_offsets) {
    const auto& parents = hand_node_parents();
    // Positions and global rotations only where they are written (position mode).
    std::array<Mat3, kHandNodes> global;
    const std::array<Vec3, kHandNodes> P =
        pos_mode ? result.track.positions[static_cast<std::size_t>(f)] : std::array<Vec3, kHandNodes>{};
    for (int n = 0; n < kHandNodes; ++n) {
        const Joint& j = m.skeleton.joints[static_cast<std::size_t>(idx[n])];
        if (j.channels.empty()) continue;
        const double* a = result.angles(f, n);
        double* v = row + j.first_channel;
        int rot0 = static_cast<int>(j.channels.size()) - 3;
        v[rot0] = a[0];
        v[rot0 + 1] = a[1];
        v[rot0 + 2] = a[2];
        if (!pos_mode) continue;
        Mat3 local = rot_x_deg(a[0]) * rot_y_deg(a[1]) * rot_z_deg(a[2]);
        int p = parents[static_cast<std::size_t>(n)];
        global[n] = p < 0 ? local : global[p] * local;
        if (p >= 0) {
            Vec3 t = transpose(global[p]) * (P[n] - P[p]);
            v[0] = t.x;
            v[1] = t.y;
            v[2] = t.z;
            if (end_offsets && hand_node_is_end(n))
                end_offsets->joints[static_cast<std::size_t>(idx[n]) + 1].offset = normalized(t);
        }
    }
    if (!pos_mode) {
        // Rotation mode: the root's position channels carry the arm's motion,
        // so that the wrist of the file follows the tracked (or estimated)
        // wrist: root + G_root * elbow OFFSET + G_elbow * hand OFFSET = wrist
        // (docs/bvh.md 4.1; the root's rotation is 0, so G_root is exactly I).
        // Only the root's and the elbow's rotations are needed for it.
        const Joint& root = m.skeleton.joints[static_cast<std::size_t>(idx[0])];
        const Vec3 elbow_offset = m.skeleton.joints[static_cast<std::size_t>(idx[1])].offset;
        const Vec3 hand_offset = m.skeleton.joints[static_cast<std::size_t>(idx[2])].offset;
        const double* a0 = result.angles(f, 0);
        const double* a1 = result.angles(f, 1);
        const Mat3 g0 = rot_x_deg(a0[0]) * rot_y_deg(a0[1]) * rot_z_deg(a0[2]);
        const Mat3 g1 = g0 * (rot_x_deg(a1[0]) * rot_y_deg(a1[1]) * rot_z_deg(a1[2]));
        const Vec3 wrist = result.track.positions[static_cast<std::size_t>(f)][2];  // (a value: [] builds the row)
        const Vec3 t = wrist - g0 * elbow_offset - g1 * hand_offset;
        row[root.first_channel] = t.x;
        row[root.first_channel + 1] = t.y;
        row[root.first_channel + 2] = t.z;
    }
}

// A left hand is solved mirrored (docs/skeleton.md 5); its geometric outputs
// must be the real left hand. With M = diag(-1, 1, 1), FK of offsets M o and
// local rotations M L M gives M times the mirrored FK; for L = Rx(a) Ry(b)
// Rz(c), M L M = Rx(a) Ry(-b) Rz(-c). So: x of every OFFSET and position
// channel negated, Y and Z rotations negated (docs/bvh.md 4.4). These are
// the channels to negate.
std::vector<int> left_negated_channels(const Motion& header) {
    std::vector<int> negate;  // channel indices
    for (const Joint& j : header.skeleton.joints)
        for (std::size_t c = 0; c < j.channels.size(); ++c)
            if (j.channels[c] == Channel::Xposition || j.channels[c] == Channel::Yrotation ||
                j.channels[c] == Channel::Zrotation)
                negate.push_back(j.first_channel + static_cast<int>(c));
    return negate;
}

}  // namespace

Motion motion_header(const SolveResult& result, BvhChannels channels) {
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
    m.frames = result.frames();
    m.frame_time_s = result.fps > 0 ? 1.0 / result.fps : 1.0 / 60.0;
    if (pos_mode && m.frames > 0) {
        std::vector<double> row(static_cast<std::size_t>(m.skeleton.channel_count()), 0.0);
        motion_frame(result, m, motion_joint_of_node(result, m), true, 0, row.data(), &m.skeleton);
    }
    if (result.track.side == HandType::Left)
        for (Joint& j : m.skeleton.joints) j.offset.x = -j.offset.x;
    return m;
}

void motion_rows(const SolveResult& result, BvhChannels channels, const Motion& header, int first, int count,
                 double* out) {
    const std::size_t nch = static_cast<std::size_t>(header.skeleton.channel_count());
    const auto idx = motion_joint_of_node(result, header);
    std::fill(out, out + static_cast<std::size_t>(count) * nch, 0.0);
    // A left hand's offsets are negated in the header; motion_frame works on
    // the mirrored skeleton, so it gets the offsets mirrored back.
    const bool left = result.track.side == HandType::Left;
    Motion mirrored;
    if (left) {
        mirrored.skeleton = header.skeleton;
        for (Joint& j : mirrored.skeleton.joints) j.offset.x = -j.offset.x;
    }
    const Motion& solved = left ? mirrored : header;
    for (int f = 0; f < count; ++f)
        motion_frame(result, solved, idx, channels == BvhChannels::Position, first + f,
                     out + static_cast<std::size_t>(f) * nch, nullptr);
    if (!left) return;
    const std::vector<int> negate = left_negated_channels(header);
    for (int f = 0; f < count; ++f)
        for (int c : negate) {
            double& v = out[static_cast<std::size_t>(f) * nch + static_cast<std::size_t>(c)];
            v = v == 0 ? 0.0 : -v;  // no "-0.000000" in the file
        }
}

Motion to_motion(const SolveResult& result, BvhChannels channels) {
    Motion m = motion_header(result, channels);
    m.values.resize(static_cast<std::size_t>(m.frames) * static_cast<std::size_t>(m.skeleton.channel_count()));
    motion_rows(result, channels, m, 0, m.frames, m.values.data());
    return m;
}

}  // namespace rosemotion
