// Fidelity of the solve on real recordings (issue 13): one first accepted
// frame for --range and in/out, the elbow of arm-less frames.
#include "test_util.hpp"

#include "formats/leap/leap_recording.hpp"
#include "solve/solver.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

using namespace rosemotion;

namespace {
const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json");

// Largest difference between the angles of `part` and frames offset.. of `whole`.
double worst_slice_difference(const SolveResult& whole, const SolveResult& part, int offset) {
    double worst = 0;
    for (int f = 0; f < part.frames(); ++f)
        for (int n = 0; n < kHandNodes; ++n)
            for (int k = 0; k < 3; ++k)
                worst = std::max(worst, std::fabs(part.angles(f, n)[k] - whole.angles(f + offset, n)[k]));
    return worst;
}
}  // namespace

TEST_CASE("fidelity: --range and in/out keep the first accepted frame as the reference (docs/angles.md 5.3)") {
    for (const std::string& file : std::vector<std::string>{kPinch, testutil::data("corpus/leap/grab.json.lz")}) {
        const Take take = read_leap_recording(file);
        auto cache = TrackCache::build(take);
        const std::vector<int> all = all_source_frames(cache->frames());
        for (ReferenceMode mode : {ReferenceMode::FirstFrame, ReferenceMode::AnyBodyHorizontal}) {
            SolveOptions o;
            o.reference = mode;
            const SolveResult whole = solve(*cache, all, o);
            SolveOptions ranged = o;
            ranged.range_first = 40;
            ranged.range_last = 60;
            const SolveResult part = solve(*cache, all, ranged);
            REQUIRE(part.frames() == 21);
            const double d = worst_slice_difference(whole, part, 39);
            CHECK(d == 0.0);
            // The same rest offsets (the skeleton of the first accepted frame).
            for (int n = 0; n < kHandNodes; ++n)
                CHECK(part.skeleton.joints[static_cast<std::size_t>(n)].offset ==
                      whole.skeleton.joints[static_cast<std::size_t>(n)].offset);
            // An in/out over the list (an edit's clip) is the same choice.
            SolveOptions inout = o;
            inout.list_in = 39;
            inout.list_out = static_cast<int>(all.size()) - 1;
            inout.range_last = 21;
            const SolveResult io = solve(*cache, all, inout);
            const int first_in = whole.track.source_frames[39];
            REQUIRE(io.frames() == 21);
            CHECK(io.track.source_frames.front() == first_in);
            const double d2 = worst_slice_difference(whole, io, 39);
            CHECK(d2 == 0.0);
            // Solving the frames 40..60 alone moves the reference: the old behaviour.
            std::vector<int> tail(all.begin() + first_in, all.end());
            const SolveResult alone = solve(*cache, tail, o);
            const double moved = worst_slice_difference(whole, alone, 39);
            std::printf(
                "%s, %s: --range 40:60 vs frames 40..60 of the whole solve: %.3g deg; in/out: %.3g deg; "
                "a solve that starts at frame 40 differs by %.3f deg\n",
                file.substr(file.rfind('/') + 1).c_str(), to_string(mode), d, d2, moved);
            if (mode == ReferenceMode::FirstFrame) CHECK(moved > 1.0);
        }
    }
}

TEST_CASE("fidelity: an arm-less frame after frames with arm data keeps the last tracked forearm") {
    // pinch-57fps (service 2.0) has no arm data: give its first 50 frames a
    // tracked arm (wrist at the carpal mean, a fixed forearm), none after.
    Take take = read_leap_recording(kPinch);
    int dropped = 0;
    for (std::size_t f = 0; f < 70 && f < take.frames.size(); ++f)
        for (Hand& h : take.frames[f].hands) {
            if (f >= 50) {
                ++dropped;
                continue;
            }
            Vec3 wrist;
            for (int d = 1; d < 5; ++d) wrist += h.digits[d].bones[0].prev_joint / 4.0;
            h.has_arm = true;
            h.arm.wrist = wrist;
            h.arm.elbow = wrist + Vec3{20, -60, 240};
            h.arm.basis = Mat3::identity();
        }
    REQUIRE(dropped > 0);
    const SolveResult r = solve(take, SolveOptions{});
    double nearest_origin = 1e300, worst_length = 0, forearm = 0;
    for (int f = 0; f < r.frames(); ++f) {
        const auto p = r.track.positions[static_cast<std::size_t>(f)];
        nearest_origin = std::min(nearest_origin, norm(p[1]));
        const bool arm =
            take.frames[static_cast<std::size_t>(r.track.source_frames[static_cast<std::size_t>(f)])].hands[0].has_arm;
        // The forearm of the last frame with arm data, kept from each later wrist.
        if (arm)
            forearm = norm(p[1] - p[2]);
        else
            worst_length = std::max(worst_length, std::fabs(norm(p[1] - p[2]) - forearm));
    }
    std::printf(
        "arm data in frames 1-50 only (%d later frames checked): elbow at least %.1f mm from the origin, forearm "
        "length kept to %.2g mm\n",
        dropped, nearest_origin, worst_length);
    CHECK(nearest_origin > 100.0);
    CHECK(worst_length < 1e-9);
    CHECK(forearm > 100.0);
    CHECK(r.track.arm_estimated);
}
