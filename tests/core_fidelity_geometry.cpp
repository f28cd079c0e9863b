// Geometry of the hand files (issue 13 items 2 and 3): a left hand's BVH (both
// channel modes) is the real left hand, not its mirror image; the angle
// tables keep the mirrored convention; rotation mode carries the arm's motion
// in the root's position channels.
//
// The left hand is pinch-57fps mirrored (positions x negated, legacy bases
// M B, type left), the way docs/skeleton.md 5 defines a left hand: its solve
// must give exactly the right hand's angles.
#include "test_util.hpp"

#include "formats/bvh/bvh_reader.hpp"
#include "formats/bvh/bvh_writer.hpp"
#include "formats/leap/leap_recording.hpp"
#include "solve/angles.hpp"
#include "solve/solver.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

using namespace rosemotion;

namespace {

Take mirrored_to_left(Take take) {
    for (Frame& fr : take.frames)
        for (Hand& h : fr.hands) {
            h.type = HandType::Left;
            h.palm.position = mirror_x(h.palm.position);
            h.palm.normal = mirror_x(h.palm.normal);
            h.palm.direction = mirror_x(h.palm.direction);
            for (Digit& d : h.digits)
                for (Bone& b : d.bones) {
                    b.prev_joint = mirror_x(b.prev_joint);
                    b.next_joint = mirror_x(b.next_joint);
                    b.basis = mirror_x(b.basis);
                }
            h.arm.elbow = mirror_x(h.arm.elbow);
            h.arm.wrist = mirror_x(h.arm.wrist);
            h.arm.basis = mirror_x(h.arm.basis);
        }
    return take;
}

// The file as written and read back (6 decimals).
Motion through_file(const Motion& m) { return parse_bvh(format_bvh(m), "hand.bvh").motion; }

// Tracked world positions of frame f (unmirrored: the real hand).
std::array<Vec3, kHandNodes> tracked(const SolveResult& r, int f) {
    auto p = r.track.positions[static_cast<std::size_t>(f)];
    if (r.track.side == HandType::Left)
        for (auto& v : p) v = mirror_x(v);
    return p;
}

// Joint index of each hand node in a motion (by name).
std::array<int, kHandNodes> node_joints(const Motion& m, HandType side) {
    std::array<int, kHandNodes> j{};
    for (int n = 0; n < kHandNodes; ++n) j[static_cast<std::size_t>(n)] = m.skeleton.find(hand_node_names(side)[n]);
    return j;
}

}  // namespace

TEST_CASE("fidelity geometry: position-mode FK is the tracked hand for both hands, tables keep one convention") {
    const Take right = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
    const Take left = mirrored_to_left(right);
    const SolveResult rr = solve(right, SolveOptions{});
    SolveOptions lo;
    lo.hand = HandType::Left;
    const SolveResult rl = solve(left, lo);
    // The tables: the left hand's angles are the right hand's (mirrored convention).
    REQUIRE(rl.angles_deg.size() == rr.angles_deg.size());
    double table = 0;
    for (std::size_t i = 0; i < rr.angles_deg.size(); ++i)
        table = std::max(table, std::fabs(rl.angles_deg[i] - rr.angles_deg[i]));
    CHECK(table < 1e-9);
    for (const SolveResult* r : {&rr, &rl}) {
        const char* side = to_string(r->track.side);
        const Motion pm = through_file(to_motion(*r, BvhChannels::Position));
        const auto pj = node_joints(pm, r->track.side);
        // For a look at the picture: rosemotion render build/tests/fid-geometry/<side>.bvh
        write_bvh(testutil::scratch_dir("fid-geometry-" + std::string(side)) + "/" + side + ".bvh", pm);
        std::vector<JointPose> pose;
        double worst = 0, vs_mirror = 0;
        for (int f = 0; f < pm.frames; ++f) {
            forward_kinematics(pm, f, pose);
            const auto P = tracked(*r, f);
            for (int n = 1; n < kHandNodes; ++n) {
                const Vec3 fk = pose[static_cast<std::size_t>(pj[static_cast<std::size_t>(n)])].position;
                worst = std::max(worst, norm(fk - P[static_cast<std::size_t>(n)]));
                vs_mirror = std::max(vs_mirror, norm(fk - mirror_x(P[static_cast<std::size_t>(n)])));
            }
        }
        std::printf(
            "%s hand, position mode: FK of the file vs every tracked joint, worst %.2g mm (vs the mirror "
            "image: %.0f mm)\n",
            side, worst, vs_mirror);
        CHECK(worst < 1e-4);
        // The table read back from the file: the solve's angles (6 decimals).
        const JointAngles back = angles_of(pm);
        const JointAngles solved = angles_of(*r);
        double worst_angle = 0;
        for (int f = 0; f < pm.frames; ++f)
            for (int n = 0; n < kHandNodes; ++n)
                for (int k = 0; k < 3; ++k) {
                    const double a = back.deg[(static_cast<std::size_t>(f) * back.joints.size() +
                                               static_cast<std::size_t>(pj[static_cast<std::size_t>(n)])) *
                                                  3 +
                                              static_cast<std::size_t>(k)];
                    worst_angle = std::max(
                        worst_angle,
                        std::fabs(
                            a -
                            solved.deg[(static_cast<std::size_t>(f) * kHandNodes + static_cast<std::size_t>(n)) * 3 +
                                       static_cast<std::size_t>(k)]));
                }
        std::printf("%s hand: angles read back from the BVH vs the solve's table, worst %.2g deg\n", side, worst_angle);
        CHECK(worst_angle < 1e-6);
    }
}

TEST_CASE("fidelity geometry: rotation mode moves with the arm, FK differs only by the change of each offset") {
    for (const char* name : {"pinch-57fps.json", "grab.json.lz", "HandSplay-110fps.json.lz", "wave.json.lz"}) {
        const Take right = read_leap_recording(testutil::data(std::string("corpus/leap/") + name));
        {
            const Take* take = &right;
            for (HandType side : {HandType::Right, HandType::Left}) {
                const Take t = side == HandType::Left ? mirrored_to_left(*take) : *take;
                SolveOptions o;
                o.hand = side;
                const SolveResult r = solve(t, o);
                const Motion rm = through_file(to_motion(r, BvhChannels::Rotation));
                const Motion pm = to_motion(r, BvhChannels::Position);  // offsets in the parent's frame per frame
                const auto rj = node_joints(rm, side), pj = node_joints(pm, side);
                const auto& parents = hand_node_parents();
                std::vector<JointPose> pose;
                double wrist = 0, excess = 0, worst = 0, span = 0, moved = 0;
                Vec3 root0;
                for (int f = 0; f < rm.frames; ++f) {
                    forward_kinematics(rm, f, pose);
                    const auto P = tracked(r, f);
                    const Vec3 root{rm.frame(f)[0], rm.frame(f)[1], rm.frame(f)[2]};
                    if (f == 0) root0 = root;
                    span = std::max(span, norm(root - root0));
                    moved = std::max(moved, norm(P[2] - tracked(r, 0)[2]));
                    wrist = std::max(wrist, norm(pose[static_cast<std::size_t>(rj[2])].position - P[2]));
                    // Bound per node: the sum over the chain from the wrist of
                    // |offset in the parent's frame now - rest offset|.
                    std::array<double, kHandNodes> bound{};
                    for (int n = 3; n < kHandNodes; ++n) {
                        const Joint& pjn =
                            pm.skeleton.joints[static_cast<std::size_t>(pj[static_cast<std::size_t>(n)])];
                        const double* v = pm.frame(f) + pjn.first_channel;
                        const Vec3 now{v[0], v[1], v[2]};
                        const Vec3 rest =
                            rm.skeleton.joints[static_cast<std::size_t>(rj[static_cast<std::size_t>(n)])].offset;
                        const int p = parents[static_cast<std::size_t>(n)];
                        bound[static_cast<std::size_t>(n)] =
                            (p >= 3 ? bound[static_cast<std::size_t>(p)] : 0.0) + norm(now - rest);
                        const double e = norm(pose[static_cast<std::size_t>(rj[static_cast<std::size_t>(n)])].position -
                                              P[static_cast<std::size_t>(n)]);
                        worst = std::max(worst, e);
                        excess = std::max(excess, e - bound[static_cast<std::size_t>(n)]);
                    }
                }
                std::printf(
                    "%s %s hand, rotation mode: the wrist moves up to %.1f mm, the root up to %.1f mm; wrist "
                    "vs tracked %.2g mm; joints off by up to %.3f mm, beyond their offsets' change by %.2g mm\n",
                    name, to_string(side), moved, span, wrist, worst, excess);
                CHECK(wrist < 1e-4);
                CHECK(excess < 1e-4);
                CHECK(moved > 5.0);
                CHECK(span > 5.0);
            }
        }
    }
}
