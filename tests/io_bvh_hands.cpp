// The hands of a body BVH (issue 13 item 5, docs/bvh.md 4.7): `info` names
// the hands with fingers, `--hand left|right` maps a hand's subtree onto
// the 27-node hand for CSV and AnyBody, the 27-node positions are the BVH's
// forward kinematics, and a hand that cannot be mapped is a clear error.
#include "test_util.hpp"

#include "formats/bvh/bvh_hands.hpp"
#include "formats/bvh/bvh_reader.hpp"
#include "formats/gltf/gltf.hpp"
#include "model/frame_store.hpp"
#include "solve/track_cache.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

using namespace rosemotion;

namespace {

std::string corpus(const std::string& name) { return testutil::data("corpus/bvh/" + name); }

// The body BVHs of the corpus whose hands have all five finger chains, and
// whether their finger chains start at the carpal base.
struct FingerFile {
    const char* name;
    bool left, right, metacarpals;
};
const FingerFile kFingerFiles[] = {
    {"rokoko_jesse_dance.bvh", true, true, true},
    {"mixamo_20tab_freebvh.bvh", true, true, false},
    {"odd_animutils_frametime_18digits.bvh", true, true, true},
    {"odd_leapmotion_hello_world_frames_mismatch.bvh", false, true, false},
};

// CSV rows: joint -> per frame (x, y, z); empty cells as NaN.
std::map<std::string, std::vector<std::array<double, 3>>> read_csv(const std::string& path) {
    std::map<std::string, std::vector<std::array<double, 3>>> out;
    std::istringstream in(read_file(path));
    bool header = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("#", 0) == 0) continue;
        if (!header) {
            header = true;
            continue;
        }
        std::vector<std::string> c;
        std::stringstream ss(line);
        for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
        if (c.size() < 6) continue;
        std::array<double, 3> v{};
        for (int k = 0; k < 3; ++k) v[static_cast<std::size_t>(k)] = c[3 + k].empty() ? NAN : std::stod(c[3 + k]);
        out[c[2]].push_back(v);
    }
    return out;
}

bool is_finger_joint(const std::string& j) {
    if (j.ends_with("_Nub")) return false;
    for (const char* f : {"Thumb", "Index", "Middle", "Ring", "Pinky"})
        if (j.find(f) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("bvh hands: info names the hands with fingers of every corpus BVH") {
    for (const std::string& path : testutil::list_dir(testutil::data("corpus/bvh"), ".bvh")) {
        const std::string name = std::filesystem::path(path).filename().string();
        const auto r = testutil::run({testutil::exe(), "info", path});
        CHECK(r.exit_code == 0);
        const auto at = r.out.find("hands:");
        REQUIRE(at != std::string::npos);
        const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
        std::printf("%s: %s\n", name.c_str(), line.substr(0, 300).c_str());
        const FingerFile* ff = nullptr;
        for (const FingerFile& f : kFingerFiles)
            if (name == f.name) ff = &f;
        if (ff) {
            if (ff->left) CHECK(line.find("maps onto the 27-node hand with --hand left") != std::string::npos);
            if (ff->right) CHECK(line.find("maps onto the 27-node hand with --hand right") != std::string::npos);
            CHECK(line.find("with 5 finger chains") != std::string::npos);
        } else {
            CHECK(line.find("maps onto") == std::string::npos);
        }
    }
    // CMU: the hands have only a thumb and an index stub.
    const auto cmu = testutil::run({testutil::exe(), "info", corpus("cmu_01_01_mb.bvh")});
    CHECK(cmu.out.find("left hand (LeftHand) with 2 finger chains") != std::string::npos);
    CHECK(cmu.out.find("cannot be mapped onto the 27-node hand") != std::string::npos);
}

TEST_CASE("bvh hands: the 27-node positions are the BVH forward kinematics of the mapped joints") {
    for (const FingerFile& ff : kFingerFiles) {
        const BvhReadResult bvh = read_bvh(corpus(ff.name));
        for (HandType side : {HandType::Left, HandType::Right}) {
            if (side == HandType::Left ? !ff.left : !ff.right) continue;
            BvhHandMap map;
            const Take take = bvh_hand_take(bvh.motion, {side}, ff.name, &map);
            REQUIRE(map.hands.size() == 1);
            const BvhHandChains& c = map.hands[0];
            CHECK(c.has_metacarpal(1) == ff.metacarpals);
            CHECK(take.info.carpals_estimated == !ff.metacarpals);
            CHECK(take.info.bases_reconstructed);
            REQUIRE(static_cast<int>(take.frames.size()) == bvh.motion.frames);
            const auto store = FrameStore::from_take(Take(take));
            const Mat3 axes = up_axis_rotation(guess_bvh_frame(bvh.motion).up);
            std::vector<JointPose> pose;
            double worst = 0;
            int compared = 0;
            for (int f = 0; f < bvh.motion.frames; ++f) {
                forward_kinematics(bvh.motion, f, pose);
                Vec3 nodes[kHandNodes];
                hand_node_positions(*store, f, 0, nodes);
                // The nodes of a left hand are its mirror image (docs/skeleton.md 5).
                auto fk = [&](int j) {
                    const Vec3 p = axes * pose[static_cast<std::size_t>(j)].position * map.mm_per_unit;
                    return side == HandType::Left ? mirror_x(p) : p;
                };
                auto diff = [&](int node, int joint) {
                    worst = std::max(worst, norm(nodes[node] - fk(joint)));
                    ++compared;
                };
                if (c.elbow >= 0) {  // else the wrist is estimated (docs/skeleton.md 6.1)
                    diff(1, c.elbow);
                    diff(2, c.joint);
                }
                const std::vector<int> thumb = c.used(0);
                for (int k = 0; k < 4; ++k) diff(3 + k, thumb[static_cast<std::size_t>(k)]);
                for (int d = 1; d < 5; ++d) {
                    const std::vector<int> u = c.used(d);
                    const int first = 7 + 5 * (d - 1);
                    const int skip = c.has_metacarpal(d) ? 0 : 1;  // estimated carpal base: not compared
                    for (std::size_t k = 0; k < u.size(); ++k) diff(first + skip + static_cast<int>(k), u[k]);
                }
            }
            std::printf("%s --hand %s: %d joint positions compared over %d frames, max |27-node - FK| = %.3g mm\n",
                        ff.name, to_string(side), compared, bvh.motion.frames, worst);
            CHECK(worst < 1e-9);
        }
    }
}

namespace {

// Flexion (X, degrees, the solve's sign: negative is flexion) of the MCP,
// PIP and DIP nodes of the four fingers over all frames, AnyBody reference.
struct Flexion {
    double lo = 1e9, hi = -1e9;  // over every finger joint kept
    double pip_mean = 0;         // mean PIP flexion of index..ring over frames
};

Flexion flexion_of(const std::map<std::string, std::vector<std::array<double, 3>>>& csv, const std::string& side,
                   const std::vector<std::string>& skip) {
    Flexion out;
    int n = 0;
    for (const char* finger : {"Index", "Middle", "Ring", "Pinky"})
        for (int k = 2; k <= 4; ++k) {
            const std::string joint = side + "Hand" + finger + std::to_string(k);
            if (std::find(skip.begin(), skip.end(), joint) != skip.end()) continue;
            const auto it = csv.find(joint);
            REQUIRE(it != csv.end());
            for (const auto& v : it->second) {
                out.lo = std::min(out.lo, v[0]);
                out.hi = std::max(out.hi, v[0]);
                if (k == 3 && std::string(finger) != "Pinky") {
                    out.pip_mean += v[0];
                    ++n;
                }
            }
        }
    out.pip_mean /= std::max(n, 1);
    return out;
}

}  // namespace

TEST_CASE("bvh hands: convert --hand to CSV and AnyBody gives finger flexion in the anatomical range") {
    const std::string dir = testutil::scratch_dir("bvh-hands");
    // Expected mean PIP flexion (index..ring, degrees) of each hand's pose:
    // the fingers of these files hold one pose for the whole take (rokoko:
    // 18 degrees at every finger joint, mixamo's right hand curled).
    struct Case {
        const char* file;
        const char* side;
        double pip_lo, pip_hi;
    };
    const Case cases[] = {
        {"rokoko_jesse_dance.bvh", "left", -25, -10},
        {"rokoko_jesse_dance.bvh", "right", -25, -10},
        {"mixamo_20tab_freebvh.bvh", "left", -35, -10},
        {"mixamo_20tab_freebvh.bvh", "right", -110, -70},
        {"odd_animutils_frametime_18digits.bvh", "left", -40, -10},
        {"odd_animutils_frametime_18digits.bvh", "right", -40, -10},
    };
    for (const Case& c : cases) {
        const std::string side = c.side[0] == 'l' ? "Left" : "Right";
        const std::string csv = dir + "/" + std::string(c.file) + "." + c.side + ".csv";
        const auto r = testutil::run(
            {testutil::exe(), "convert", corpus(c.file), csv, "--hand", c.side, "--reference", "anybody-horizontal"});
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        CHECK(r.err.find("mapped onto the 27-node hand skeleton") != std::string::npos);
        // Rokoko's right hand: the file's own DIP joints turn the distal
        // phalanges back (RightHandIndex3 ... Yrotation 178): convert says
        // so, and those nodes are left out of the range check.
        std::vector<std::string> skip;
        if (std::string(c.file) == "rokoko_jesse_dance.bvh" && side == "Right") {
            CHECK(r.err.find("turn back by more than 120 degrees at RightHandIndex3, RightHandMiddle3, RightHandRing3, "
                             "RightHandPinky3") != std::string::npos);
            skip = {"RightHandIndex4", "RightHandMiddle4", "RightHandRing4", "RightHandPinky4"};
        } else {
            CHECK(r.err.find("turn back") == std::string::npos);
        }
        const auto table = read_csv(csv);
        const Flexion fx = flexion_of(table, side, skip);
        std::printf("%s --hand %s: finger MCP/PIP/DIP flexion %.1f .. %.1f deg, mean PIP %.1f deg\n", c.file, c.side,
                    fx.lo, fx.hi, fx.pip_mean);
        CHECK(fx.lo >= -120);  // no finger joint flexes further than ~110 degrees
        CHECK(fx.hi <= 45);    // nor hyperextends beyond ~45 (MCP)
        CHECK(fx.pip_mean >= c.pip_lo);
        CHECK(fx.pip_mean <= c.pip_hi);
        for (const auto& [joint, rows] : table) {
            CHECK(rows.size() == static_cast<std::size_t>(read_bvh(corpus(c.file)).motion.frames));
            if (is_finger_joint(joint)) CHECK(joint.rfind(side, 0) == 0);
        }
        // AnyBody: the nine files, metacarpals and hand of adult size.
        const std::string ab = dir + "/" + std::string(c.file) + "." + c.side + ".anybody";
        const auto a =
            testutil::run({testutil::exe(), "convert", corpus(c.file), ab, "--to", "anybody", "--hand", c.side});
        REQUIRE_MESSAGE(a.exit_code == 0, a.err);
        CHECK(testutil::list_dir(ab, ".any").size() == 9);
        const std::string fl = read_file(ab + "/FingerLength.any");
        CHECK(fl.find("BVH body skeleton (" + std::string(c.side) + " hand mapped onto the 27-node hand)") !=
              std::string::npos);
        auto value = [&](const std::string& name) {
            const auto at = fl.find(name + " = DesignVar(");
            REQUIRE(at != std::string::npos);
            return std::stod(fl.substr(at + name.size() + 13));
        };
        const double hand = value("HandLength"), mc = value("Finger2MCLength"), fore = value("LowerArmLength");
        std::printf("  AnyBody: HandLength %.3f m, Finger2MCLength %.3f m, LowerArmLength %.3f m\n", hand, mc, fore);
        CHECK(hand > 0.14);
        CHECK(hand < 0.25);
        CHECK(mc > 0.03);
        CHECK(mc < 0.09);
        CHECK(fore > 0.15);
        CHECK(fore < 0.40);
    }
}

TEST_CASE("bvh hands: a moving hand (Leap's hello-world BVH) flexes within the anatomical range") {
    // The one corpus BVH with moving fingers that maps: frame 1 is its rest
    // pose (every channel 0), frame 2 a glitch of the file (rIndex1 -150 and
    // -168 degrees, back to 35 and -8 in frame 3), the rest a smooth motion.
    const std::string dir = testutil::scratch_dir("bvh-hands-moving");
    const std::string csv = dir + "/hw.csv";
    const auto r = testutil::run(
        {testutil::exe(), "convert", corpus("odd_leapmotion_hello_world_frames_mismatch.bvh"), csv, "--hand", "right"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    const auto table = read_csv(csv);
    double lo = 1e9, hi = -1e9, frame2 = 0, pip_max = 0;
    for (const auto& [joint, rows] : table) {
        if (!is_finger_joint(joint) || joint.find("Thumb") != std::string::npos || joint.back() == '1') continue;
        REQUIRE(rows.size() == 83);
        frame2 = std::max(frame2, std::fabs(rows[1][0]));
        for (std::size_t f = 2; f < rows.size(); ++f) {
            lo = std::min(lo, rows[f][0]);
            hi = std::max(hi, rows[f][0]);
            if (joint.back() == '3') pip_max = std::max(pip_max, -rows[f][0]);
        }
    }
    std::printf(
        "hello world --hand right, frames 3-83: finger MCP/PIP/DIP flexion %.1f .. %.1f deg (PIP up to %.1f); "
        "frame 2 (the file's glitch): up to %.1f deg\n",
        lo, hi, pip_max, frame2);
    CHECK(lo >= -120);
    CHECK(hi <= 45);
    CHECK(pip_max > 30);  // the fingers do flex in this take
}

TEST_CASE("bvh hands: both hands of a body, by --hand both and by default where the output holds both") {
    const std::string dir = testutil::scratch_dir("bvh-hands-both");
    const std::string rokoko = corpus("rokoko_jesse_dance.bvh");
    const auto r = testutil::run({testutil::exe(), "convert", rokoko, dir + "/both.csv", "--hand", "both"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    const auto table = read_csv(dir + "/both.csv");
    CHECK(table.count("RightHandIndex2") == 1);
    CHECK(table.count("LeftHandIndex2") == 1);
    CHECK(table.at("LeftHandIndex2").size() == 1007);
    // Without --hand: a CSV of the body is the body's own joints; a .trc holds both mapped hands.
    const auto own = testutil::run({testutil::exe(), "convert", rokoko, dir + "/own.csv"});
    REQUIRE(own.exit_code == 0);
    CHECK(read_csv(dir + "/own.csv").count("LeftInHandIndex") == 1);
    const auto trc = testutil::run({testutil::exe(), "convert", rokoko, dir + "/both.trc"});
    REQUIRE_MESSAGE(trc.exit_code == 0, trc.err);
    CHECK(trc.out.find("54 markers") != std::string::npos);
    CHECK(trc.err.find("both hands of the body map onto the 27-node hand") != std::string::npos);
    const auto one = testutil::run({testutil::exe(), "convert", rokoko, dir + "/left.trc", "--hand", "left"});
    REQUIRE(one.exit_code == 0);
    CHECK(one.out.find("27 markers") != std::string::npos);
    std::printf("rokoko: --hand both CSV %zu joints; default .trc: %s", table.size(), trc.out.c_str());
}

TEST_CASE("bvh hands: a hand that cannot be mapped is a clear error, never an ignored option") {
    const std::string dir = testutil::scratch_dir("bvh-hands-errors");
    struct Case {
        const char* file;
        const char* hand;
        const char* what;
    };
    const Case cases[] = {
        {"cmu_01_01_mb.bvh", "left",
         "the left hand (LeftHand) cannot be mapped onto the 27-node hand skeleton: thumb, "
         "index finger: 2 of 4 points"},
        {"cmu_01_01_mb.bvh", "right", "the right hand (RightHand) cannot be mapped"},
        {"pymo_walk.bvh", "right", "cannot be mapped onto the 27-node hand skeleton: thumb: 2 of 4 points"},
        {"odd_sl_run_cr_only.bvh", "left", "no joints"},
        {"leapmotion_air_hand1.bvh", "right", "4 points from a base the fingers share"},
        {"leapmotion_air_hand1.bvh", "left", "no left hand joint to map"},
        {"mocapbank_crlf.bvh", "right", "no right hand joint to map"},
    };
    for (const Case& c : cases)
        for (const char* out : {"out.csv", "ab"}) {
            const std::string path = dir + "/" + out;
            std::vector<std::string> argv = {testutil::exe(), "convert", corpus(c.file), path, "--hand", c.hand};
            if (std::string(out) == "ab") argv.insert(argv.end(), {"--to", "anybody"});
            const auto r = testutil::run(argv);
            std::printf("%s --hand %s -> %s: exit %d, %s", c.file, c.hand, out, r.exit_code, r.err.c_str());
            CHECK(r.exit_code == 2);
            CHECK(r.err.rfind("rosemotion: error: " + corpus(c.file) + ": --hand " + c.hand + ": ", 0) == 0);
            CHECK(r.err.find(c.what) != std::string::npos);
            CHECK(!std::filesystem::exists(path));
        }
    // anybody run --from maps the hand the same way (dry run: nothing runs).
    const std::string main = dir + "/Main.any";
    write_file_atomic(main, "Main = {};\n");
    auto run = testutil::run({testutil::exe(), "anybody", "run", "--main", main, "--from",
                              corpus("mixamo_20tab_freebvh.bvh"), "--hand", "left", "--dry-run"});
    CHECK(run.err.find("rosemotion: error") == std::string::npos);
    run = testutil::run({testutil::exe(), "anybody", "run", "--main", main, "--from", corpus("cmu_01_01_mb.bvh"),
                         "--hand", "left", "--dry-run"});
    CHECK(run.exit_code == 2);
    CHECK(run.err.find("the left hand (LeftHand) cannot be mapped onto the 27-node hand skeleton") !=
          std::string::npos);
    // AnyBody of a body without --hand: the right hand, said in a note.
    const auto r = testutil::run(
        {testutil::exe(), "convert", corpus("mixamo_20tab_freebvh.bvh"), dir + "/default", "--to", "anybody"});
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("note: --hand right (the default) maps that hand of the body") != std::string::npos);
}

TEST_CASE("bvh hands: names of the common rigs, and a tip joint with an end site beyond it") {
    // Names: side and digit as the mapping reads them.
    CHECK(bvh_hand_side_of("Bip01 L Hand") == -1);
    CHECK(bvh_hand_side_of("hand_l") == -1);
    CHECK(bvh_hand_side_of("mixamorig:RightHand") == 1);
    CHECK(bvh_hand_side_of("L_hand_jnt") == -1);
    CHECK(bvh_hand_side_of("rhand") == 1);
    CHECK(bvh_hand_side_of("lHand") == -1);
    CHECK(bvh_digit_of("Bip01 L Finger0") == 0);
    CHECK(bvh_digit_of("Bip01_L_Finger12") == 1);
    CHECK(bvh_digit_of("Bip01 R Finger4Nub") == 4);
    CHECK(bvh_digit_of("LeftInHandIndex") == 1);
    CHECK(bvh_digit_of("R_ring_mid_jnt") == 3);
    CHECK(bvh_digit_of("R_index_mid_jnt") == 1);
    CHECK(bvh_digit_of("mixamorig:LeftHandMiddle2") == 2);
    CHECK(bvh_digit_of("pinky_01_l") == 4);
    CHECK(bvh_digit_of("LeftFirstMC") == 0);
    CHECK(bvh_digit_of("RightFifthPP") == 4);
    CHECK(bvh_digit_of("LeftFingerBase") == -1);
    CHECK(bvh_digit_of("LeftForeArm") == -1);
    // Mixamo's full rig has LeftHandIndex4 (the tip) as a joint with an End
    // Site beyond it. Made from the corpus file by turning each left-hand
    // End Site into such a joint (no channels: the frames are unchanged):
    // the mapped joints must be the same.
    const BvhReadResult bvh = read_bvh(corpus("mixamo_20tab_freebvh.bvh"));
    Motion m = bvh.motion;
    const int hand = m.skeleton.find("mixamorig:LeftHand");
    REQUIRE(hand >= 0);
    Skeleton sk;
    std::vector<int> index_of(m.skeleton.joints.size(), -1);
    int turned = 0;
    for (std::size_t j = 0; j < m.skeleton.joints.size(); ++j) {
        Joint jt = m.skeleton.joints[j];
        if (jt.parent >= 0) jt.parent = index_of[static_cast<std::size_t>(jt.parent)];
        const bool left_tip =
            jt.end_site &&
            bvh_digit_of(m.skeleton.joints[static_cast<std::size_t>(m.skeleton.joints[j].parent)].name) >= 0 &&
            m.skeleton.joints[static_cast<std::size_t>(m.skeleton.joints[j].parent)].name.find("Left") !=
                std::string::npos;
        if (left_tip) {
            const std::string parent = sk.joints[static_cast<std::size_t>(jt.parent)].name;
            jt.end_site = false;
            jt.name = parent.substr(0, parent.size() - 1) + "4";
            ++turned;
        }
        index_of[j] = static_cast<int>(sk.joints.size());
        sk.joints.push_back(jt);
        if (left_tip) {
            Joint beyond;
            beyond.parent = index_of[j];
            beyond.end_site = true;
            beyond.offset = jt.offset * 0.5;
            sk.joints.push_back(beyond);
        }
    }
    CHECK(turned == 5);
    name_end_sites(sk);
    sk.assign_channel_indices();
    REQUIRE(sk.channel_count() == m.skeleton.channel_count());
    m.skeleton = sk;
    for (const BvhHandChains& c : find_bvh_hands(m.skeleton))
        if (c.side < 0) {
            CHECK(c.chain[1].size() == 4);  // Index1..4: the end site beyond the tip left out
            CHECK(c.chain[0].size() == 4);
            CHECK_FALSE(c.has_metacarpal(1));
        }
    const Take a = bvh_hand_take(bvh.motion, {HandType::Left}, "orig");
    const Take b = bvh_hand_take(m, {HandType::Left}, "tip joints");
    REQUIRE(a.frames.size() == b.frames.size());
    double worst = 0;
    for (std::size_t f = 0; f < a.frames.size(); ++f)
        for (int d = 0; d < 5; ++d)
            for (int k = 0; k < 4; ++k) {
                const Bone& x = a.frames[f].hands[0].digits[d].bones[k];
                const Bone& y = b.frames[f].hands[0].digits[d].bones[k];
                worst = std::max({worst, norm(x.prev_joint - y.prev_joint), norm(x.next_joint - y.next_joint)});
            }
    std::printf("mixamo with LeftHand*4 tip joints and end sites beyond: max joint difference %.3g mm\n", worst);
    CHECK(worst == 0);
    CHECK(b.info.carpals_estimated);
}
