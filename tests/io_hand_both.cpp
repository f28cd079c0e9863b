// `--hand both` (issue 13 item 4, CSV part): one CSV of both hands whose
// joint names say the side; a frame without one hand has no rows of it; each
// side's angles are those of the one-hand CSV. The corpus has no two-hand
// recording, so the take is pinch-57fps plus its mirror image (a real left
// hand, docs/skeleton.md 5), the left hand missing in frames 40-49.
#include "test_util.hpp"
#include "two_hand_take.hpp"

#include "formats/bvh/bvh_reader.hpp"
#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "solve/solver.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

using namespace rosemotion;

namespace {

struct CsvRows {
    std::vector<std::string> right, left;  // "joint,x,y,z" of each side, in file order
    std::vector<int> left_frames;          // frame column of each left row
    int comments = 0;
};

// `side`: the hand of a one-hand CSV (its root row, Leap_Root, is counted
// as that side's, named as in the two-hand CSV).
CsvRows read_rows(const std::string& path, const std::string& side) {
    CsvRows out;
    std::istringstream in(read_file(path));
    bool header = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("#", 0) == 0) {
            ++out.comments;
            continue;
        }
        if (!header) {
            header = true;
            continue;
        }
        const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
        std::string rest = line.substr(c2 + 1);                   // joint,x,y,z
        if (rest.rfind("Leap_Root", 0) == 0) rest = side + rest;  // a one-hand CSV's root
        if (rest.rfind("Left", 0) == 0) {
            out.left.push_back(rest);
            out.left_frames.push_back(std::stoi(line.substr(0, c1)));
        } else {
            out.right.push_back(rest);
        }
    }
    return out;
}

}  // namespace

TEST_CASE("hand both: one CSV of both hands, rows absent where a hand is missing, each side as its own CSV") {
    const std::string dir = testutil::scratch_dir("hand-both");
    const std::string path = testutil::write_two_hand_take(dir);
    const std::string x = testutil::exe();
    auto both = testutil::run({x, "convert", path, dir + "/both.csv", "--hand", "both"});
    REQUIRE_MESSAGE(both.exit_code == 0, both.err);
    REQUIRE(testutil::run({x, "convert", path, dir + "/right.csv", "--hand", "right"}).exit_code == 0);
    REQUIRE(testutil::run({x, "convert", path, dir + "/left.csv", "--hand", "left"}).exit_code == 0);
    const CsvRows b = read_rows(dir + "/both.csv", ""), r = read_rows(dir + "/right.csv", "Right"),
                  l = read_rows(dir + "/left.csv", "Left");
    std::printf("--hand both: %zu right rows, %zu left rows (one-hand CSVs: %zu and %zu); %d comment lines\n",
                b.right.size(), b.left.size(), r.right.size(), l.left.size(), b.comments);
    CHECK(b.right.size() == 133 * 27);
    CHECK(b.left.size() == (133 - 10) * 27);
    CHECK(b.right == r.right);  // the right hand's rows are those of --hand right
    CHECK(b.left == l.left);    // and the left hand's those of --hand left
    bool none_missing = true;
    for (int f : b.left_frames) none_missing = none_missing && (f < 40 || f > 49);
    CHECK(none_missing);  // no left rows in the frames without a left hand
    CHECK(read_file(dir + "/both.csv").find("# both hands") == 0);

    // Outputs that hold one hand say so instead of writing one.
    auto any = testutil::run({x, "convert", path, dir + "/both-any", "--to", "anybody", "--hand", "both"});
    CHECK(any.exit_code == 2);
    CHECK(any.err.find("rosemotion: error: --hand both: AnyBody interpolation files hold one hand") == 0);
    CHECK(!std::filesystem::exists(dir + "/both-any"));
}

TEST_CASE("hand both: the default for a two-hand take where the output holds both, one hand for AnyBody and .mot") {
    const std::string dir = testutil::scratch_dir("hand-both-default");
    const std::string path = testutil::write_two_hand_take(dir);
    const std::string x = testutil::exe();
    const char* note = "note: the recording holds both hands: both are written";
    // CSV, BVH and glTF without --hand: the files --hand both writes, byte for byte.
    for (const char* ext : {".csv", ".bvh", ".glb"}) {
        const std::string def = dir + "/default" + ext, both = dir + "/both" + ext, right = dir + "/right" + ext;
        const auto d = testutil::run({x, "convert", path, def});
        REQUIRE_MESSAGE(d.exit_code == 0, d.err);
        CHECK(d.err.find(note) != std::string::npos);
        REQUIRE(testutil::run({x, "convert", path, both, "--hand", "both"}).exit_code == 0);
        const auto r = testutil::run({x, "convert", path, right, "--hand", "right"});
        REQUIRE(r.exit_code == 0);
        CHECK(r.err.find(note) == std::string::npos);
        std::printf("default %s: %zu bytes (= --hand both: %s; --hand right: %zu bytes)\n", ext, read_file(def).size(),
                    read_file(def) == read_file(both) ? "yes" : "no", read_file(right).size());
        CHECK(read_file(def) == read_file(both));
        CHECK(read_file(def) != read_file(right));
    }
    // TRC and C3D: both hands' markers by default, one with --hand.
    for (const char* ext : {".trc", ".c3d"}) {
        const std::string def = dir + "/default" + ext, right = dir + "/right" + ext, left = dir + "/left" + ext;
        const auto d = testutil::run({x, "convert", path, def});
        REQUIRE_MESSAGE(d.exit_code == 0, d.err);
        CHECK(d.err.find(note) != std::string::npos);
        CHECK(d.out.find("54 markers") != std::string::npos);
        const auto r = testutil::run({x, "convert", path, right, "--hand", "right"});
        REQUIRE(r.exit_code == 0);
        CHECK(r.out.find("27 markers") != std::string::npos);
        const auto l = testutil::run({x, "convert", path, left, "--hand", "left"});
        REQUIRE(l.exit_code == 0);
        CHECK(l.out.find("27 markers") != std::string::npos);
        std::printf("%s: default %s; --hand right %s", ext, d.out.c_str(), r.out.c_str());
    }
    const std::string trc = read_file(dir + "/default.trc");
    const std::string header = trc.substr(0, trc.find("\n\n"));
    CHECK(header.find("\tRightLeap_Root\t") != std::string::npos);  // marker names unique over both hands
    CHECK(header.find("\tLeftLeap_Root\t") != std::string::npos);
    CHECK(header.find("\tLeftHandIndex2\t") != std::string::npos);
    CHECK(read_file(dir + "/left.trc").find("\tLeftHandIndex2\t") != std::string::npos);
    CHECK(read_file(dir + "/right.trc").find("LeftHand") == std::string::npos);
    // .mot and AnyBody hold one hand: the right one by default, and --hand both is refused with the reason.
    const auto mot = testutil::run({x, "convert", path, dir + "/d.mot"});
    REQUIRE(mot.exit_code == 0);
    CHECK(mot.out.find("(right hand") != std::string::npos);
    CHECK(mot.err.find(note) == std::string::npos);
    const auto mot2 = testutil::run({x, "convert", path, dir + "/b.mot", "--hand", "both"});
    CHECK(mot2.exit_code == 2);
    CHECK(mot2.err.find("rosemotion: error: --hand both: an OpenSim .mot holds one hand") == 0);
    CHECK(!std::filesystem::exists(dir + "/b.mot"));
    const auto any = testutil::run({x, "convert", path, dir + "/any", "--to", "anybody"});
    REQUIRE(any.exit_code == 0);
    CHECK(any.err.find(note) == std::string::npos);
    CHECK(read_file(dir + "/any/Finger2.any").find("RightHandIndex2") != std::string::npos);
    std::printf(".mot default: %s--hand both to .mot: %s", mot.out.c_str(), mot2.err.c_str());
}

TEST_CASE("hand both: one BVH hierarchy, FK of each hand is its tracked hand, a missing hand holds its last pose") {
    const std::string dir = testutil::scratch_dir("hand-both-bvh");
    const std::string path = testutil::write_two_hand_take(dir);
    const Take take = read_take_file(path).take;
    const std::string x = testutil::exe();
    for (const char* channels : {"position", "rotation"}) {
        CAPTURE(channels);
        const std::string out = dir + "/both-" + channels + ".bvh";
        auto run = testutil::run({x, "convert", path, out, "--hand", "both", "--channels", channels});
        REQUIRE_MESSAGE(run.exit_code == 0, run.err);
        CHECK(run.err.find(
                  "note: the left hand is missing in 10 of 133 frames (frames 40-49); it holds its last pose there") !=
              std::string::npos);
        const Motion m = read_bvh(out).motion;
        REQUIRE(m.frames == 133);
        REQUIRE(m.skeleton.joints.front().name == "Leap_Root");
        std::vector<JointPose> pose;
        double worst[2] = {0, 0}, held_worst = 0, wrist_worst = 0;
        for (HandType side : {HandType::Right, HandType::Left}) {
            SolveOptions o;
            o.hand = side;
            const SolveResult r = solve(take, o);
            // The one-hand file of this side, written by convert.
            const std::string one = dir + "/one-" + channels + "-" + to_string(side) + ".bvh";
            REQUIRE(
                testutil::run({x, "convert", path, one, "--hand", to_string(side), "--channels", channels}).exit_code ==
                0);
            const Motion om = read_bvh(one).motion;
            std::vector<JointPose> one_pose;
            const auto names = hand_node_names(side);
            std::array<int, kHandNodes> j{};
            for (int n = 0; n < kHandNodes; ++n) {
                j[static_cast<std::size_t>(n)] = m.skeleton.find(names[static_cast<std::size_t>(n)]);
                if (n > 0) REQUIRE(j[static_cast<std::size_t>(n)] > 0);
            }
            for (int f = 0; f < m.frames; ++f) {
                // The solve's frame of this merged frame: the same source
                // frame, or the last one before it (held).
                int i = 0;
                while (i + 1 < r.frames() && r.track.source_frames[static_cast<std::size_t>(i) + 1] <= f) ++i;
                const bool held = r.track.source_frames[static_cast<std::size_t>(i)] != f;
                auto p = r.track.positions[static_cast<std::size_t>(i)];
                if (side == HandType::Left)
                    for (auto& v : p) v = mirror_x(v);
                forward_kinematics(m, f, pose);
                forward_kinematics(om, i, one_pose);
                wrist_worst = std::max(wrist_worst, norm(pose[static_cast<std::size_t>(j[2])].position - p[2]));
                for (int n = 1; n < kHandNodes; ++n) {
                    // Position mode: the tracked joint; rotation mode: the
                    // one-hand file's joint (it differs from the tracked one
                    // by how much each offset changed, docs/bvh.md 4).
                    const Vec3 expect = std::string(channels) == "position"
                                            ? p[static_cast<std::size_t>(n)]
                                            : one_pose[static_cast<std::size_t>(n)].position;
                    const double d =
                        norm(pose[static_cast<std::size_t>(j[static_cast<std::size_t>(n)])].position - expect);
                    if (held)
                        held_worst = std::max(held_worst, d);
                    else
                        worst[side == HandType::Left] = std::max(worst[side == HandType::Left], d);
                }
            }
        }
        std::printf(
            "--hand both, %s channels: FK vs the %s, right %.2g mm, left %.2g mm at worst; held frames "
            "vs the last pose %.2g mm; wrists vs the tracked ones %.2g mm\n",
            channels, std::string(channels) == "position" ? "tracked joints" : "one-hand files", worst[0], worst[1],
            held_worst, wrist_worst);
        CHECK(worst[0] < 1e-3);  // 6 decimals in the files
        CHECK(worst[1] < 1e-3);
        CHECK(held_worst < 1e-3);
        CHECK(wrist_worst < 1e-3);
    }
}
