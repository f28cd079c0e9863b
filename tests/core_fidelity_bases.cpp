// Rebuilt bone bases do not flip (issue 13 item 1, docs/skeleton.md 7): on
// every corpus recording without bases, no finger joint's rotation jumps by
// more than 20 degrees between consecutive frames while the bones it depends
// on and the palm move by less than 5 degrees; pinch-57fps with its bases
// stripped still agrees with the golden angles; the frame-by-frame (live)
// path gives the same bases as the batch reader.
#include "test_util.hpp"

#include "formats/leap/leap_recording.hpp"
#include "formats/leap/lzstring.hpp"
#include "solve/reconstruct.hpp"
#include "solve/solver.hpp"
#include "util/io_util.hpp"

#include "model/hand_record.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

using namespace rosemotion;

namespace {

double rotation_angle_deg(const Mat3& R) {
    const double c = std::clamp((R[0][0] + R[1][1] + R[2][2] - 1) / 2, -1.0, 1.0);
    return std::acos(c) * kRadToDeg;
}

double direction_angle_deg(Vec3 a, Vec3 b) {
    if (norm(a) < 1e-6 || norm(b) < 1e-6) return 0;  // no direction (a zero-length metacarpal)
    return std::acos(std::clamp(dot(normalized(a), normalized(b)), -1.0, 1.0)) * kRadToDeg;
}

struct JumpCount {
    int jumps = 0, pairs = 0;
    double worst_quiet = 0;  ///< largest rotation change where everything involved moved < 5 deg
    std::string worst_at;
};

// The measure of issue 13 item 1 over one solved track.
JumpCount count_jumps(const SolveResult& r) {
    const auto& parents = hand_node_parents();
    JumpCount c;
    for (int f = 1; f < r.frames(); ++f) {
        const auto B0 = r.track.bases[static_cast<std::size_t>(f - 1)], B1 = r.track.bases[static_cast<std::size_t>(f)];
        const auto P0 = r.track.positions[static_cast<std::size_t>(f - 1)],
                   P1 = r.track.positions[static_cast<std::size_t>(f)];
        const double palm = rotation_angle_deg(B1[2] * transpose(B0[2]));
        for (int n = 3; n < kHandNodes; ++n) {
            if (hand_node_is_end(n)) continue;
            const int p = parents[static_cast<std::size_t>(n)];
            // The joint's rotation relative to its parent, and its change.
            const Mat3 L0 = transpose(B0[p]) * B0[n], L1 = transpose(B1[p]) * B1[n];
            const double change = rotation_angle_deg(L1 * transpose(L0));
            // Bones involved: the node's own (to its child n + 1) and its parent's.
            double moved = std::max(palm, direction_angle_deg(P0[n + 1] - P0[n], P1[n + 1] - P1[n]));
            if (p >= 3) moved = std::max(moved, direction_angle_deg(P0[n] - P0[p], P1[n] - P1[p]));
            ++c.pairs;
            if (moved >= 5) continue;
            if (change > c.worst_quiet) {
                c.worst_quiet = change;
                c.worst_at =
                    "frame " + std::to_string(f + 1) + " " + r.skeleton.joints[static_cast<std::size_t>(n)].name;
            }
            if (change > 20) ++c.jumps;
        }
    }
    return c;
}

}  // namespace

TEST_CASE("fidelity bases: no flips on the corpus recordings without bases") {
    int total = 0;
    for (const char* name : {"HandSplay-110fps.json.lz", "grab.json.lz", "wave.json.lz"}) {
        const Take take = read_leap_recording(testutil::data(std::string("corpus/leap/") + name));
        REQUIRE(take.info.bases_reconstructed);
        for (HandType side : {HandType::Right, HandType::Left}) {
            bool any = false;
            for (const Frame& fr : take.frames)
                for (const Hand& h : fr.hands) any = any || (h.type == side && h.has_fingers);
            if (!any) continue;
            SolveOptions o;
            o.hand = side;
            const JumpCount c = count_jumps(solve(take, o));
            std::printf(
                "%s %s hand: %d jumps > 20 deg with bones and palm moving < 5 deg (%d joint-frame pairs; "
                "largest such change %.2f deg at %s)\n",
                name, to_string(side), c.jumps, c.pairs, c.worst_quiet, c.worst_at.c_str());
            CHECK_MESSAGE(c.jumps == 0, name << " " << to_string(side));
            total += c.jumps;
        }
    }
    std::printf("rebuilt bases: %d jumps in all\n", total);
}

TEST_CASE("fidelity bases: pinch-57fps with its bases stripped still agrees with the golden angles") {
    const Take with = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
    Take stripped = with;
    ReconstructHistory history;
    for (Frame& fr : stripped.frames)
        for (Hand& h : fr.hands) reconstruct_bone_bases(h, &history);
    for (ReferenceMode mode : {ReferenceMode::FirstFrame, ReferenceMode::AnyBodyHorizontal}) {
        SolveOptions o;
        o.reference = mode;
        const SolveResult a = solve(with, o), b = solve(stripped, o);
        REQUIRE(a.frames() == b.frames());
        double worst = 0;
        std::size_t worst_i = 0;
        for (std::size_t i = 0; i < a.angles_deg.size(); ++i)
            if (std::fabs(a.angles_deg[i] - b.angles_deg[i]) > worst)
                worst = std::fabs(a.angles_deg[i] - b.angles_deg[i]), worst_i = i;
        const std::string worst_at = "frame " + std::to_string(worst_i / (kHandNodes * 3) + 1) + " " +
                                     a.skeleton.joints[worst_i / 3 % kHandNodes].name;
        const JumpCount c = count_jumps(b);
        std::printf(
            "pinch-57fps, bases stripped and rebuilt, %s reference: worst difference from the golden angles "
            "%.4f deg (%s); %d jumps\n",
            to_string(mode), worst, worst_at.c_str(), c.jumps);
        // The tolerance is the first-frame one (issue 13); the AnyBody
        // reference compares absolute bone orientations, where the roll the
        // positions cannot show stays visible (printed for information).
        if (mode == ReferenceMode::FirstFrame) CHECK(worst < 0.03);
        CHECK(c.jumps == 0);
    }
}

TEST_CASE("fidelity bases: frame-by-frame parsing (live) rebuilds the same bases as the batch reader") {
    const std::string path = testutil::data("corpus/leap/grab.json.lz");
    const Take batch = read_leap_recording(path);
    const nlohmann::json doc = nlohmann::json::parse(lz_decompress_base64(read_file(path)));
    ReconstructHistory history;
    auto live = TrackCache::create("live");
    int frames = 0;
    for (const auto& j : doc.at("frames")) {
        Frame f;
        bool had_bases = true;
        if (!parse_v6_frame_json(j.dump(), f, had_bases, nullptr, &history)) continue;
        CHECK_FALSE(had_bases);
        // No carpal positions either: each live hand says its carpal bases
        // are estimated, and a take's record keeps that (docs/skeleton.md 6.2).
        for (const Hand& h : f.hands) {
            CHECK(h.carpals_estimated);
            TakeHandRecord rec;
            encode_hand(h, rec);
            CHECK(decode_hand(rec).carpals_estimated);
        }
        live->push(f);
        ++frames;
    }
    auto whole = TrackCache::build(batch);
    REQUIRE(live->frames() == whole->frames());
    CHECK(live->carpals_estimated);  // as the batch reader's cache
    CHECK(whole->carpals_estimated);
    int rows = 0, same = 0;
    for (HandType side : {HandType::Right, HandType::Left}) {
        REQUIRE(live->rows(side) == whole->rows(side));
        for (int r = 0; r < live->rows(side); ++r) {
            bool eq = true;
            const auto a = live->bases(side, r), b = whole->bases(side, r);
            for (std::size_t n = 0; n < kHandNodes; ++n)
                for (int i = 0; i < 3; ++i)
                    for (int k = 0; k < 3; ++k) eq = eq && a[n][i][k] == b[n][i][k];
            same += eq;
            ++rows;
        }
    }
    std::printf("grab: %d frames parsed one at a time and pushed: %d of %d rows bit-equal to the batch cache\n", frames,
                same, rows);
    CHECK(same == rows);
}
