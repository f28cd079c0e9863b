// BVH reader and writer: the corpus, dialect quirks, located errors for
// malformed input, the writer's exact output, round trips and FK.
#include "test_util.hpp"

#include "bench/bench_bvh.hpp"
#include "formats/bvh/bvh_reader.hpp"
#include "formats/bvh/bvh_writer.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <stdexcept>

using namespace rosemotion;

namespace {

// docs/bvh.md 6 reference, plus a second (zero) frame.
const char* kGood =
    "HIERARCHY\n"                                                                 // 1
    "ROOT Root\n"                                                                 // 2
    "{\n"                                                                         // 3
    "\tOFFSET 0 0 0\n"                                                            // 4
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "\tJOINT Arm\n"                                                               // 6
    "\t{\n"                                                                       // 7
    "\t\tOFFSET 0 10 0\n"                                                         // 8
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"                              // 9
    "\t\tEnd Site\n"                                                              // 10
    "\t\t{\n"                                                                     // 11
    "\t\t\tOFFSET 5 0 0\n"                                                        // 12
    "\t\t}\n"                                                                     // 13
    "\t}\n"                                                                       // 14
    "}\n"                                                                         // 15
    "MOTION\n"                                                                    // 16
    "Frames: 2\n"                                                                 // 17
    "Frame Time: 0.0333333\n"                                                     // 18
    "1 2 3 30 45 60 10 20 70\n"                                                   // 19
    "0 0 0 0 0 0 0 0 0\n";                                                        // 20

std::string replace(std::string s, const std::string& from, const std::string& to) {
    auto i = s.find(from);
    REQUIRE_MESSAGE(i != std::string::npos, from);
    return s.replace(i, from.size(), to);
}
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t i = 0; (i = s.find(from, i)) != std::string::npos; i += to.size()) s.replace(i, from.size(), to);
    return s;
}
std::string lower(std::string s) {
    for (char& c : s)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return s;
}

/// what() of the InputError parsing `text` throws ("" and a failure if none).
std::string error_of(const std::string& text, const std::string& file = "t.bvh") {
    try {
        parse_bvh(text, file);
    } catch (const InputError& e) {
        return e.what();
    } catch (const std::exception& e) {
        FAIL("not an InputError: " << e.what());
        return "";
    }
    FAIL("parsed without an error:\n" << text.substr(0, 400));
    return "";
}

#define CHECK_ERROR(text, where, what)                        \
    do {                                                      \
        std::string e_ = error_of(text);                      \
        INFO(e_);                                             \
        CHECK(e_.rfind("t.bvh:" where ": expected", 0) == 0); \
        CHECK(e_.find(what) != std::string::npos);            \
    } while (0)

std::string corpus(const std::string& name) { return testutil::data("corpus/bvh/" + name); }
std::vector<std::string> corpus_files() { return testutil::list_dir(testutil::data("corpus/bvh"), ".bvh"); }

/// Lines of a text split on any line ending.
std::vector<std::string> split_lines(const std::string& s) {
    std::vector<std::string> v;
    std::string cur;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '\n' || s[i] == '\r') {
            v.push_back(cur);
            cur.clear();
            if (s[i] == '\r' && i + 1 < s.size() && s[i + 1] == '\n') ++i;
        } else {
            cur += s[i];
        }
    }
    if (!cur.empty()) v.push_back(cur);
    return v;
}

bool has_warning(const BvhReadResult& r, const std::string& part) {
    for (auto& w : r.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("bvh corpus: every file loads") {
    auto files = corpus_files();
    CHECK(files.size() == 12);
    for (auto& f : files) {
        INFO(f);
        BvhReadResult r;
        CHECK_NOTHROW(r = read_bvh(f));
        const Skeleton& sk = r.motion.skeleton;
        CHECK(sk.joints.size() > 5);
        CHECK(r.motion.frames > 0);
        CHECK(r.motion.values.size() == static_cast<std::size_t>(r.motion.frames) * sk.channel_count());
        CHECK(r.motion.frame_time_s > 0);
        int next = 0;
        for (auto& j : sk.joints) {
            CHECK(j.first_channel == next);
            next += static_cast<int>(j.channels.size());
            if (j.end_site) {
                CHECK(j.channels.empty());
                CHECK(j.name.find("_Nub") != std::string::npos);
            }
        }
        for (double v : r.motion.values) REQUIRE(std::isfinite(v));
        std::vector<JointPose> pose;
        forward_kinematics(r.motion, r.motion.frames - 1, pose);
    }
}

TEST_CASE("bvh corpus: file quirks") {
    auto walk = read_bvh(corpus("pymo_walk.bvh"));
    CHECK(walk.motion.frames == 1064);
    CHECK(walk.warnings.empty());
    CHECK(walk.motion.skeleton.joints[0].name == "Hips");
    CHECK(walk.motion.skeleton.joints[0].offset == Vec3{11.2666, 35.4190, -54.3259});
    CHECK(walk.motion.frame(0)[0] == -6.5115);
    CHECK(walk.motion.skeleton.find("Head_Nub") >= 0);

    auto hello = read_bvh(corpus("odd_leapmotion_hello_world_frames_mismatch.bvh"));
    CHECK(hello.motion.frames == 83);  // declares 82, has 83 complete lines, no final newline
    REQUIRE(hello.warnings.size() == 1);
    CHECK(hello.warnings[0].find("odd_leapmotion_hello_world_frames_mismatch.bvh:108: ") != std::string::npos);
    CHECK(hello.warnings[0].find("82") != std::string::npos);

    auto shy = read_bvh(corpus("odd_sl_shy_trailing_lines.bvh"));
    CHECK(shy.motion.frames == 100);
    REQUIRE(shy.warnings.size() == 1);
    CHECK(shy.warnings[0].find("odd_sl_shy_trailing_lines.bvh:220: ignoring 24 lines") != std::string::npos);

    auto cr = read_bvh(corpus("odd_sl_run_cr_only.bvh"));
    CHECK(cr.motion.frames == 31);
    CHECK(cr.warnings.empty());

    auto crlf = read_bvh(corpus("mocapbank_crlf.bvh"));
    CHECK(crlf.motion.frames == 455);

    auto anim = read_bvh(corpus("odd_animutils_frametime_18digits.bvh"));
    CHECK(anim.motion.frame_time_s == 0.013888888888888888);
    CHECK(anim.motion.skeleton.joints[0].offset.x == -9.03919179143e-24);

    auto mix = read_bvh(corpus("mixamo_20tab_freebvh.bvh"));
    CHECK(mix.motion.skeleton.joints[0].name == "mixamorig:Hips");

    auto air = read_bvh(corpus("leapmotion_air_hand1.bvh"));
    int hand = air.motion.skeleton.find("rHand");
    REQUIRE(hand > 0);
    CHECK(air.motion.skeleton.joints[static_cast<std::size_t>(hand)].channels.size() == 6);

    auto cmu = read_bvh(corpus("cmu_01_01_mb.bvh"));
    CHECK(cmu.motion.frame_time_s == 0.0083333);
    CHECK(cmu.motion.frames == 2752);
}

TEST_CASE("bvh FK of the docs/bvh.md 6 good.bvh reference") {
    auto r = parse_bvh(kGood, "good.bvh");
    CHECK(r.warnings.empty());
    REQUIRE(r.motion.skeleton.joints.size() == 3);
    CHECK(r.motion.skeleton.joints[2].name == "Arm_Nub");
    CHECK(r.motion.skeleton.joints[2].end_site);
    CHECK(r.motion.skeleton.joints[1].first_channel == 6);
    std::vector<JointPose> pose;
    forward_kinematics(r.motion, 0, pose);
    CHECK(pose[0].position == Vec3{1, 2, 3});
    for (int a = 0; a < 3; ++a) {
        CHECK(std::fabs(pose[1].position[a] - Vec3{-2.536, 8.124, 10.071}[a]) < 1e-3);
        CHECK(std::fabs(pose[2].position[a] - Vec3{-7.114, 9.811, 8.979}[a]) < 1e-3);
    }
}

TEST_CASE("bvh dialects: BOM, line ends, case, spacing, numbers") {
    const auto ref = parse_bvh(kGood, "good.bvh").motion;
    auto same = [&](const std::string& text) {
        BvhReadResult r;
        REQUIRE_NOTHROW(r = parse_bvh(text, "t.bvh"));
        CHECK(r.motion.skeleton.joints.size() == 3);
        CHECK(r.motion.frames == 2);
        CHECK_MESSAGE(r.motion.values == ref.values, text);
        CHECK(r.motion.frame_time_s == ref.frame_time_s);
        return r;
    };
    const std::string good = kGood;
    same("\xEF\xBB\xBF" + good);
    same(replace_all(good, "\n", "\r\n"));
    same(replace_all(good, "\n", "\r"));
    same(replace_all(good, "\t", "    "));
    same(good.substr(0, good.size() - 1));  // no final newline
    auto lc = same(replace(lower(good), "frames: 2", "frames:2"));
    CHECK(lc.motion.skeleton.joints[1].name == "arm");
    same(replace(good, "End Site", "End site"));
    same(replace(good, "End Site", "End Site tip"));
    same(replace(replace(good, "ROOT Root\n{", "ROOT Root {"), "JOINT Arm\n\t{", "JOINT Arm{"));
    same(replace(good, "Frames: 2", "Frames:\t2"));
    same(replace(good, "Frame Time: 0.0333333", "Frame Time:\t.0333333"));
    same(replace(good, "\n0 0 0 0 0 0 0 0 0", "\n\n   0 0  0\t0 0 0 0 0 -0  \n\n"));
    same(replace(good, "1 2 3 30 45 60 10 20 70", "+1 2e0 0.3E+01 +3.0e1 45.0 600e-1 1e1 20. 70"));

    auto named = parse_bvh(replace(good, "JOINT Arm", "JOINT mixamorig:Left Arm"), "t.bvh");
    CHECK(named.motion.skeleton.joints[1].name == "mixamorig:Left Arm");
    CHECK(named.motion.skeleton.joints[2].name == "mixamorig:Left Arm_Nub");

    auto ft = parse_bvh(replace(good, "0.0333333", "0.013888888888888888"), "t.bvh");
    CHECK(ft.motion.frame_time_s == 0.013888888888888888);
}

TEST_CASE("bvh dialects: channel counts, several roots, nub names, frame counts") {
    const std::string good = kGood;
    // 1 and 2 channels; a non-root joint with 6.
    auto r = parse_bvh(replace(replace(good, "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
                                       "CHANNELS 1 Yrotation"),
                               "1 2 3 30 45 60 10 20 70\n0 0 0 0 0 0 0 0 0", "60 10 20 70\n0 0 0 0"),
                       "t.bvh");
    CHECK(r.motion.skeleton.joints[0].channels == std::vector<Channel>{Channel::Yrotation});
    CHECK(r.motion.skeleton.joints[1].first_channel == 1);
    auto six = parse_bvh(replace(replace(good, "CHANNELS 3 Zrotation Xrotation Yrotation",
                                         "CHANNELS 6 Zrotation Xposition Yrotation Yposition Zposition Xrotation"),
                                 "10 20 70\n0 0 0 0 0 0 0 0 0", "10 0 20 10 0 70\n0 0 0 0 0 0 0 0 0 0 0 0"),
                         "t.bvh");
    CHECK(six.motion.skeleton.joints[1].channels.size() == 6);
    CHECK(six.motion.skeleton.channel_count() == 12);
    auto two =
        parse_bvh(replace(replace(good, "CHANNELS 3 Zrotation Xrotation Yrotation", "channels 2 zrotation xrotation"),
                          "10 20 70\n0 0 0 0 0 0 0 0 0", "10 20\n0 0 0 0 0 0 0 0"),
                  "t.bvh");
    CHECK(two.motion.skeleton.channel_count() == 8);

    // A JOINT already called "Arm_Nub": the end site gets a suffix.
    auto nub = parse_bvh(replace(replace(good, "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 5 0 0\n\t\t}\n",
                                         "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 5 0 0\n\t\t}\n"
                                         "\t\tJOINT Arm_Nub\n\t\t{\n\t\t\tOFFSET 1 0 0\n\t\t\tCHANNELS 0\n"
                                         "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 1 0 0\n\t\t\t}\n\t\t}\n"),
                                 "", ""),
                         "t.bvh");
    REQUIRE(nub.motion.skeleton.joints.size() == 5);
    CHECK(nub.motion.skeleton.joints[2].name == "Arm_Nub_2");
    CHECK(nub.motion.skeleton.joints[3].name == "Arm_Nub");
    CHECK(nub.motion.skeleton.joints[4].name == "Arm_Nub_Nub");

    // Frames: disagreeing with the lines present.
    auto fewer = parse_bvh(replace(good, "Frames: 2", "Frames: 5"), "t.bvh");
    CHECK(fewer.motion.frames == 2);
    CHECK(has_warning(fewer, "t.bvh:17: Frames: declares 5 frames but the file has 2"));
    auto more = parse_bvh(replace(good, "Frames: 2", "Frames: 1"), "t.bvh");
    CHECK(more.motion.frames == 2);
    CHECK(has_warning(more, "t.bvh:17: "));
    auto junk = parse_bvh(good + "# exported by something\n1 2\n\x01\x02\n", "t.bvh");
    CHECK(junk.motion.frames == 2);
    CHECK(has_warning(junk, "t.bvh:21: ignoring 3 lines after the last frame"));
    auto zero = parse_bvh(
        replace(replace(good, "Frames: 2", "Frames: 0"), "1 2 3 30 45 60 10 20 70\n0 0 0 0 0 0 0 0 0\n", ""), "t.bvh");
    CHECK(zero.motion.frames == 0);
    CHECK(zero.warnings.empty());

    // Two roots: loaded, warned.
    std::string two_roots = replace(good, "MOTION", "ROOT Other\n{\n\tOFFSET 0 0 0\n\tCHANNELS 1 Xrotation\n}\nMOTION");
    two_roots = replace_all(two_roots, "10 20 70\n", "10 20 70 5\n");
    two_roots = replace(two_roots, "0 0 0 0 0 0 0 0 0\n", "0 0 0 0 0 0 0 0 0 0\n");
    auto tr = parse_bvh(two_roots, "t.bvh");
    CHECK(tr.motion.skeleton.joints.size() == 4);
    CHECK(has_warning(tr, "t.bvh:16: more than one ROOT"));
}

TEST_CASE("bvh malformed input: located errors") {
    const std::string good = kGood;
    CHECK_ERROR("", "1:1", "HIERARCHY");
    CHECK_ERROR("  \n\n", "3:1", "found end of file");
    CHECK_ERROR(std::string("\x7f"
                            "ELF\x02\x01\x01\0\0\0",
                            10),
                "1:1", "'\\x7fELF\\x02\\x01\\x01\\x00");
    CHECK_ERROR("HIERARCHY\n", "2:1", "ROOT");
    CHECK_ERROR(good.substr(0, good.find("MOTION")), "16:1", "expected MOTION");
    CHECK_ERROR(replace(good, "Frame Time: 0.0333333\n", ""), "18:1", "'Frame Time:'");
    CHECK_ERROR(replace(good, "Frame Time: 0.0333333", "Frame Time:"), "18:12", "frame time");
    CHECK_ERROR(replace(good, "Frames: 2\n", ""), "17:1",
                "expected 'Frames:' after MOTION, found 'Frame Time: 0.0333333'");
    CHECK_ERROR(replace(good, "Frame Time:", "Frame Tme:"), "18:1", "found 'Frame Tme: 0.0333333'");
    CHECK_ERROR(replace(good, "Frames: 2", "Frames: two"), "17:9", "frame count");
    CHECK_ERROR(replace(good, "Frames: 2", "Frames: 99999999999"), "17:9", "at most");
    CHECK_ERROR(replace(good, "Frames: 2", "Frames 2"), "17:8", "':'");
    // Braces.
    CHECK_ERROR(replace(good, "\t}\n}\n", "\t}\n"), "15:1", "expected '}' to close ROOT 'Root' opened at line 2");
    CHECK_ERROR(replace(good, "}\nMOTION", "}\n}\nMOTION"), "16:1", "found '}'");
    CHECK_ERROR(replace(good, "\tJOINT Arm\n\t{\n", "\tJOINT Arm\n"), "7:3", "expected '{' after JOINT 'Arm'");
    CHECK_ERROR(replace(good, "\t\tEnd Site\n", "\t\tEnd\n"), "10:6", "'Site'");
    CHECK_ERROR(replace(good, "JOINT Arm", "JOINT"), "6:7", "joint name");
    CHECK_ERROR(replace(good, "\t\t\tOFFSET 5 0 0\n", ""), "12:3", "expected OFFSET in the End Site of 'Arm'");
    CHECK_ERROR(replace(good, "OFFSET 0 10 0", "OFFSET 0 10 0\n\t\tOFFSET 0 10 0"), "9:3", "one OFFSET");
    CHECK_ERROR(replace(good, "\t\tCHANNELS 3", "\t\tCHANELS 3"), "9:3", "found 'CHANELS'");
    // Channels.
    CHECK_ERROR(replace(good, "CHANNELS 3 Zrotation Xrotation", "CHANNELS 3 Zrotation Wrotation"), "9:24",
                "channel name");
    CHECK_ERROR(replace(good, "CHANNELS 3 Zrotation", "CHANNELS 4 Zrotation"), "10:3", "found 'End'");
    CHECK_ERROR(replace(good, "CHANNELS 3 Zrotation", "CHANNELS -3 Zrotation"), "9:12", "channel count");
    // Offsets.
    CHECK_ERROR(replace(good, "OFFSET 0 10 0", "OFFSET 0 nan 0"), "8:12", "finite");
    CHECK_ERROR(replace(good, "OFFSET 0 10 0", "OFFSET 0 1e999 0"), "8:12", "finite");
    CHECK_ERROR(replace(good, "OFFSET 0 10 0", "OFFSET 0 1,5 0"), "8:12", "'1,5'");
    CHECK_ERROR(replace(good, "OFFSET 0 10 0", "OFFSET 0 10"), "9:3", "found 'CHANNELS'");
    // Frame values.
    CHECK_ERROR(replace(good, "0 0 0 0 0 0 0 0 0", "0 0 0 0 0 0 0 0"), "20:16",
                "expected 9 values in frame 2, found 8");
    CHECK_ERROR(replace(good, "0 0 0 0 0 0 0 0 0", "0 0 0 0 0 0 0 0 0 0 0"), "20:19",
                "expected 9 values in frame 2, found 11");
    CHECK_ERROR(replace(good, "1 2 3 30", "1 2 x 30"), "19:5",
                "expected a number (value 3 of 9 in frame 1), found 'x'");
    CHECK_ERROR(replace(good, "1 2 3 30", "1 2 nan 30"), "19:5", "finite");
    CHECK_ERROR(replace(good, "1 2 3 30", "1 2 -inf 30"), "19:5", "finite");
    CHECK_ERROR(replace(good, "1 2 3 30", "1 2 1e400 30"), "19:5", "finite");
    CHECK_ERROR(replace(good, "1 2 3 30", "1 2 3.0.0 30"), "19:5", "'3.0.0'");
    CHECK_ERROR(replace(good, "1 2 3 30", "1 2 ++3 30"), "19:5", "a number");
    CHECK_ERROR(replace(good, "0 0 0 0 0 0 0 0 0", "# comment"), "20:1", "a number");
    CHECK_ERROR(replace(good, "0 0 0 0 0 0 0 0 0", std::string("0 0 \0\xff 0", 8)), "20:5", "\\x00\\xff");
    CHECK_ERROR(replace(good, "0 0 0 0 0 0 0 0 0", "0 0 0 0 0 0 0 0 nan"), "20:17", "finite");
    // Non-finite values past the declared frames are errors too, not junk.
    CHECK_ERROR(good + "0 0 0 0 inf 0 0 0 0\n", "21:9", "finite");
    // Truncated: inside the last declared frame; CRLF and CR-only text.
    CHECK_ERROR(good.substr(0, good.size() - 9), "20:10", "found 5 (the file ends here)");
    CHECK_ERROR(replace_all(good, "\n", "\r\n").substr(0, good.size() + 20 - 10), "20:10", "found 5");
    CHECK_ERROR(replace_all(good, "\n", "\r").substr(0, good.size() - 9), "20:10", "found 5");
}

TEST_CASE("bvh malformed corpus files: truncated, mutated, never a crash") {
    const std::string walk = read_file(corpus("pymo_walk.bvh"));
    const auto lines = split_lines(walk);
    // Cut in the middle of frame line 500 (file line 147 + 500 = 647).
    std::size_t cut = 0;
    for (int i = 0; i < 646; ++i) cut = walk.find('\n', cut) + 1;
    {
        std::string e = error_of(walk.substr(0, cut + lines[646].size() / 2), "walk.bvh");
        INFO(e);
        CHECK(e.rfind("walk.bvh:647:", 0) == 0);
        CHECK(e.find("expected 72 values in frame 500") != std::string::npos);
    }
    // Cut at a line boundary: fewer frames than declared, a warning.
    auto short_walk = parse_bvh(walk.substr(0, cut), "walk.bvh");
    CHECK(short_walk.motion.frames == 499);
    CHECK(has_warning(short_walk, "walk.bvh:146: Frames: declares 1064"));
    // Cut inside the hierarchy.
    {
        std::string e = error_of(walk.substr(0, walk.find("JOINT RightUpLeg") + 8), "walk.bvh");
        INFO(e);
        CHECK(e.find("expected '{' after JOINT 'Ri'") != std::string::npos);
    }
    // Every prefix of the reference file: parses or gives a located InputError.
    const std::string good = kGood;
    for (std::size_t n = 0; n <= good.size(); ++n) {
        try {
            parse_bvh(std::string_view(good).substr(0, n), "t.bvh");
        } catch (const InputError& e) {
            CHECK(e.line() > 0);
            CHECK(e.message().rfind("expected", 0) == 0);
        }
    }
    // Random byte mutations of a real file.
    const std::string hello = read_file(corpus("odd_leapmotion_hello_world_frames_mismatch.bvh"));
    std::mt19937 rng(12345);
    const char junk[] = {'\0', '\r', '\n', ' ', '{', '}', '-', '+', '.', 'e', 'x', '\xff', '9', '\t'};
    int errors = 0;
    for (int k = 0; k < 400; ++k) {
        std::string m = hello;
        int edits = 1 + static_cast<int>(rng() % 4);
        for (int i = 0; i < edits; ++i) {
            std::size_t at = rng() % m.size();
            switch (rng() % 3) {
                case 0:
                    m[at] = junk[rng() % sizeof junk];
                    break;
                case 1:
                    m.erase(at, 1 + rng() % 40);
                    break;
                default:
                    m.insert(at, 1, junk[rng() % sizeof junk]);
                    break;
            }
        }
        try {
            auto r = parse_bvh(m, "m.bvh");
            CHECK(r.motion.values.size() ==
                  static_cast<std::size_t>(r.motion.frames) * r.motion.skeleton.channel_count());
        } catch (const InputError& e) {
            ++errors;
            CHECK(e.line() > 0);
            CHECK(e.message().rfind("expected", 0) == 0);
        }
    }
    CHECK(errors > 50);
}

TEST_CASE("bvh writer: exact text of the reference") {
    auto m = parse_bvh(kGood, "good.bvh").motion;
    m.frame_time_s = 1.0 / 120;
    m.frame(1)[3] = -1e-9;  // rounds to -0.000000, as printf does
    m.frame(1)[4] = 0.1234565;
    m.frame(1)[5] = 123456.5;
    const std::string expected =
        "HIERARCHY\n"
        "ROOT Root\n"
        "{\n"
        "\tOFFSET 0.000000 0.000000 0.000000\n"
        "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "\tJOINT Arm\n"
        "\t{\n"
        "\t\tOFFSET 0.000000 10.000000 0.000000\n"
        "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
        "\t\tEnd Site\n"
        "\t\t{\n"
        "\t\t\tOFFSET 5.000000 0.000000 0.000000\n"
        "\t\t}\n"
        "\t}\n"
        "}\n"
        "MOTION\n"
        "Frames: 2\n"
        "Frame Time: 0.00833333333\n"
        "1.000000 2.000000 3.000000 30.000000 45.000000 60.000000 10.000000 20.000000 70.000000\n"
        "0.000000 0.000000 0.000000 -0.000000 0.123456 123456.500000 0.000000 0.000000 0.000000\n";
    CHECK(format_bvh(m) == expected);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6f", 0.1234565);
    CHECK(std::string(buf) == "0.123456");  // the double is just below the tie

    BvhWriteOptions two;
    two.decimals = 2;
    std::string t = format_bvh(m, two);
    CHECK(t.find("\t\tOFFSET 0.00 10.00 0.00\n") != std::string::npos);
    CHECK(t.find("\n1.00 2.00 3.00 30.00 45.00 60.00 10.00 20.00 70.00\n") != std::string::npos);

    // No frames: one rest-pose frame (positions = OFFSET).
    Motion rest = m;
    rest.frames = 0;
    rest.values.clear();
    rest.skeleton.joints[0].offset = {1, 2, 3};
    std::string rt = format_bvh(rest);
    CHECK(rt.find("Frames: 1\nFrame Time: 0.00833333333\n"
                  "1.000000 2.000000 3.000000 0.000000 0.000000 0.000000 0.000000 0.000000 0.000000\n") !=
          std::string::npos);
}

TEST_CASE("bvh writer: fixed-decimal numbers equal printf") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1, 1);
    char buf[512];
    auto check = [&](double x, int d) {
        std::snprintf(buf, sizeof buf, "%.*f", d, x);
        std::string got = format_fixed(x, d);
        if (got != buf) {
            FAIL_CHECK(x << " with " << d << " decimals: " << got << " != " << buf);
        }
    };
    const double specials[] = {0.0,
                               -0.0,
                               0.5,
                               1.5,
                               2.5,
                               -2.5,
                               0.125,
                               0.0000005,
                               0.0000015,
                               1e-7,
                               -1e-7,
                               0.1234565,
                               999999.9999995,
                               1e11,
                               1e12,
                               123456789012.345678,
                               1e15,
                               1e17,
                               1e20,
                               1.7976931348623157e308,
                               -4.9e-324,
                               9007199254740993.0,
                               0.045,
                               1.005,
                               2.675};
    for (int d = 0; d <= 17; ++d)
        for (double x : specials) check(x, d);
    for (int i = 0; i < 200000; ++i) {
        int e = static_cast<int>(rng() % 30) - 12;
        double x = unit(rng) * std::pow(10.0, e);
        check(x, i % 10);
    }
    // Decimal ties and near-ties at 6 decimals.
    for (int i = 0; i < 20000; ++i) {
        double x = (static_cast<double>(rng() % 2000000000) + 0.5) / 1e6;
        check(x, 6);
        check(std::nextafter(x, 0.0), 6);
        check(std::nextafter(x, 1e300), 6);
    }
    CHECK_THROWS_AS(format_fixed(std::nan(""), 6), std::invalid_argument);
}

TEST_CASE("bvh writer: locale independent") {
    auto m = parse_bvh(kGood, "good.bvh").motion;
    m.frame(0)[0] = 1.5;
    const std::string before = format_bvh(m);
    const char* names[] = {"de_DE.UTF-8", "de_DE.utf8", "fi_FI.UTF-8", "fr_FR.UTF-8"};
    std::string old = std::setlocale(LC_ALL, nullptr);
    bool any = false;
    for (auto n : names)
        if (std::setlocale(LC_ALL, n)) {
            any = true;
            break;
        }
    std::string after = format_bvh(m);
    auto back = parse_bvh(after, "t.bvh");
    std::setlocale(LC_ALL, old.c_str());
    if (!any) MESSAGE("no comma-decimal locale installed; checked the C locale only");
    CHECK(after == before);
    CHECK(back.motion.frame(0)[0] == 1.5);
}

TEST_CASE("bvh writer: refuses what no BVH can hold") {
    auto m = parse_bvh(kGood, "good.bvh").motion;
    auto message = [](const Motion& mm) -> std::string {
        try {
            (void)format_bvh(mm);
        } catch (const std::invalid_argument& e) {
            return e.what();
        }
        return "";
    };
    Motion nan = m;
    nan.frame(1)[7] = std::nan("");
    std::string e = message(nan);
    CHECK(e.find("joint 'Arm' channel Xrotation in frame 2 (index 1)") != std::string::npos);
    Motion inf = m;
    inf.frame(0)[0] = -HUGE_VAL;
    CHECK(message(inf).find("joint 'Root' channel Xposition in frame 1 (index 0)") != std::string::npos);
    Motion off = m;
    off.skeleton.joints[1].offset.y = std::nan("");
    CHECK(message(off).find("OFFSET of joint 'Arm'") != std::string::npos);
    Motion ft = m;
    ft.frame_time_s = 0;
    CHECK(message(ft).find("frame time") != std::string::npos);
    Motion size = m;
    size.values.pop_back();
    CHECK(message(size).find("values") != std::string::npos);
    Motion layout = m;
    layout.skeleton.joints[1].first_channel = 0;
    CHECK(message(layout).find("first_channel") != std::string::npos);
    Motion roots = m;
    roots.skeleton.joints[1].parent = -1;
    CHECK(message(roots).find("2 roots") != std::string::npos);
    // Nothing is written when formatting fails.
    std::string dir = testutil::scratch_dir("bvh-refuse");
    CHECK_THROWS_AS(write_bvh(dir + "/x.bvh", nan), std::invalid_argument);
    CHECK_FALSE(std::filesystem::exists(dir + "/x.bvh"));
}

TEST_CASE("bvh writer: streamed in blocks, the same text and the same errors as the whole motion") {
    // A motion of many blocks (the writer streams 2,048 frames at a time),
    // its value layout not the identity (a joint's channels out of order).
    auto m = parse_bvh(kGood, "good.bvh").motion;
    const std::size_t nch = static_cast<std::size_t>(m.skeleton.channel_count());
    Motion big = m;
    big.frames = 5000;
    big.values.resize(nch * 5000);
    for (std::size_t i = 0; i < big.values.size(); ++i) big.values[i] = std::sin(0.37 * static_cast<double>(i)) * 90;
    const std::string dir = testutil::scratch_dir("bvh-streamed");
    auto rows = [&](const Motion& mm) {
        return [&mm, nch](int first, int count, double* out) {
            std::copy_n(mm.values.begin() + static_cast<std::ptrdiff_t>(first * nch), count * nch, out);
        };
    };
    for (int decimals : {6, 3}) {
        BvhWriteOptions o;
        o.decimals = decimals;
        Motion header = big;
        header.values.clear();
        write_bvh_streamed(dir + "/big.bvh", header, rows(big), o);
        CHECK(read_file(dir + "/big.bvh") == format_bvh(big, o));
    }
    // No frames: the rest pose, as format_bvh writes it.
    Motion none = m;
    none.frames = 0;
    none.values.clear();
    write_bvh_streamed(dir + "/none.bvh", none, [](int, int, double*) { FAIL("no frames to ask for"); });
    CHECK(read_file(dir + "/none.bvh") == format_bvh(none));
    // A bad value in a later block names its frame; nothing is written.
    Motion nan = big;
    nan.values[4321 * nch + 2] = std::nan("");
    Motion header = nan;
    header.values.clear();
    std::string e;
    try {
        write_bvh_streamed(dir + "/nan.bvh", header, rows(nan));
    } catch (const std::invalid_argument& ex) {
        e = ex.what();
    }
    CHECK(e.find("in frame 4322 (index 4321)") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir + "/nan.bvh"));
}

TEST_CASE("bvh writer: names, end sites, joint order") {
    auto m = parse_bvh(kGood, "good.bvh").motion;
    m.skeleton.joints[0].name = "mixamorig:Hips";
    m.skeleton.joints[1].name = "mixamorig Hips";
    auto names = bvh_output_names(m.skeleton);
    CHECK(names == std::vector<std::string>{"mixamorig_Hips", "mixamorig_Hips_2", "mixamorig_Hips_2_Nub"});
    m.skeleton.joints[1].name = "3rd-finger.L";
    CHECK(bvh_output_names(m.skeleton)[1] == "_3rd_finger_L");
    BvhWriteOptions keep;
    keep.sanitize_names = false;
    CHECK(format_bvh(m, keep).find("ROOT mixamorig:Hips\n") != std::string::npos);
    m.skeleton.joints[1].name = "two words";
    CHECK_THROWS_AS(format_bvh(m, keep), std::invalid_argument);

    // A leaf JOINT without End Site gets one; without the option it does not.
    Motion leaf = parse_bvh(kGood, "good.bvh").motion;
    leaf.skeleton.joints.pop_back();
    std::string t = format_bvh(leaf);
    CHECK(t.find("\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 0 0\n\t\t}\n\t}\n}\nMOTION") != std::string::npos);
    BvhWriteOptions no_nub;
    no_nub.add_end_sites = false;
    CHECK(format_bvh(leaf, no_nub).find("End Site") == std::string::npos);

    // Joints not in depth-first order (parent before child, siblings' subtrees
    // interleaved): written depth first, value columns follow their joints.
    Motion bfs;
    bfs.frame_time_s = 0.01;
    auto add = [&](const char* name, int parent, Vec3 off, std::vector<Channel> ch) {
        Joint j;
        j.name = name;
        j.parent = parent;
        j.offset = off;
        j.channels = std::move(ch);
        bfs.skeleton.joints.push_back(j);
    };
    const std::vector<Channel> rot = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    add("root", -1, {}, {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Yrotation});
    add("a", 0, {1, 0, 0}, rot);
    add("b", 0, {0, 1, 0}, rot);
    add("a1", 1, {1, 0, 0}, rot);
    add("b1", 2, {0, 2, 0}, {Channel::Xrotation});
    bfs.skeleton.assign_channel_indices();
    bfs.frames = 3;
    for (int i = 0; i < bfs.frames * bfs.skeleton.channel_count(); ++i) bfs.values.push_back((i * 7 % 23) - 11.5);
    auto back = parse_bvh(format_bvh(bfs), "t.bvh").motion;
    std::vector<std::string> order;
    for (auto& j : back.skeleton.joints) order.push_back(j.name);
    CHECK(order == std::vector<std::string>{"root", "a", "a1", "a1_Nub", "b", "b1", "b1_Nub"});
    std::vector<JointPose> p0, p1;
    for (int f = 0; f < bfs.frames; ++f) {
        forward_kinematics(bfs, f, p0);
        forward_kinematics(back, f, p1);
        for (std::size_t i = 0; i < bfs.skeleton.joints.size(); ++i) {
            int k = back.skeleton.find(bfs.skeleton.joints[i].name);
            CHECK(norm(p0[i].position - p1[static_cast<std::size_t>(k)].position) < 1e-9);
        }
    }
}

TEST_CASE("bvh round trip of every corpus file") {
    std::string dir = testutil::scratch_dir("bvh-roundtrip");
    for (auto& f : corpus_files()) {
        INFO(f);
        const Motion a = read_bvh(f).motion;
        std::string out = dir + "/" + std::filesystem::path(f).filename().string();
        write_bvh(out, a);
        const std::string text = read_file(out);
        // docs/bvh.md 3 shape.
        CHECK(text.rfind("HIERARCHY\nROOT ", 0) == 0);
        CHECK(text.find('\r') == std::string::npos);
        CHECK(text.find("  ") == std::string::npos);
        CHECK(text.find(" \n") == std::string::npos);
        CHECK(text.find("\n\n") == std::string::npos);
        CHECK(text.back() == '\n');
        auto lines = split_lines(text);
        std::size_t motion = 0;
        while (motion < lines.size() && lines[motion] != "MOTION") ++motion;
        REQUIRE(motion + 2 < lines.size());
        CHECK(lines[motion + 1] == "Frames: " + std::to_string(a.frames));
        CHECK(lines[motion + 2].rfind("Frame Time: ", 0) == 0);
        CHECK(lines.size() == motion + 3 + static_cast<std::size_t>(a.frames));
        for (std::size_t i = 2; i < motion; ++i) {
            std::string l = lines[i].substr(lines[i].find_first_not_of('\t'));
            bool ok = l == "{" || l == "}" || l == "End Site" || l.rfind("JOINT ", 0) == 0 ||
                      l.rfind("OFFSET ", 0) == 0 || l.rfind("CHANNELS ", 0) == 0;
            CHECK_MESSAGE(ok, lines[i]);
        }

        BvhReadResult r = read_bvh(out);
        CHECK(r.warnings.empty());
        const Motion& b = r.motion;
        const auto names = bvh_output_names(a.skeleton);
        REQUIRE(b.skeleton.joints.size() == a.skeleton.joints.size());
        for (std::size_t i = 0; i < a.skeleton.joints.size(); ++i) {
            const Joint& x = a.skeleton.joints[i];
            const Joint& y = b.skeleton.joints[i];
            CHECK(y.name == names[i]);
            CHECK(y.parent == x.parent);
            CHECK(y.end_site == x.end_site);
            CHECK(y.channels == x.channels);
            CHECK(y.first_channel == x.first_channel);
            for (int k = 0; k < 3; ++k)
                CHECK(std::fabs(y.offset[k] - x.offset[k]) <= 5e-7 + 1e-15 * std::fabs(x.offset[k]));
        }
        CHECK(b.frames == a.frames);
        CHECK(std::fabs(b.frame_time_s - a.frame_time_s) <= 1e-9 * a.frame_time_s);
        REQUIRE(b.values.size() == a.values.size());
        double worst = 0;
        for (std::size_t i = 0; i < a.values.size(); ++i)
            worst = std::max(worst, std::fabs(a.values[i] - b.values[i]) / (1 + 1e-9 * std::fabs(a.values[i])));
        CHECK(worst <= 5.000001e-7);
        // Writing the read-back motion again gives the same text.
        CHECK(format_bvh(b) == text);
    }
}

TEST_CASE("bvh bench helper") {
    std::string dir = testutil::scratch_dir("bvh-bench");
    // 15,000 frames (~8.5 MB) also take read_bvh's large-file path.
    auto r = bench_bvh(corpus("pymo_walk.bvh"), 15000, dir + "/walk.bvh", 1);
    CHECK(r.frames == 15000);
    CHECK(r.mb > 8.4);
    CHECK(r.read_mb_s > 0);
    CHECK(r.write_mb_s > 0);
    CHECK(r.read_file_mb_s > 0);
    CHECK(r.write_file_mb_s > 0);
    CHECK_FALSE(std::filesystem::exists(dir + "/walk.bvh.rewritten.bvh"));
    auto back = read_bvh(dir + "/walk.bvh");
    CHECK(back.motion.frames == 15000);
    CHECK(back.warnings.empty());
    auto same = parse_bvh(read_file(dir + "/walk.bvh"), dir + "/walk.bvh");
    CHECK(same.motion.values == back.motion.values);
    auto walk = read_bvh(corpus("pymo_walk.bvh")).motion;
    CHECK(std::equal(walk.values.begin(), walk.values.end(), back.motion.values.begin()));
    MESSAGE("bench (15000 frames): parse " << r.read_mb_s << " MB/s, format " << r.write_mb_s << " MB/s, read_bvh "
                                           << r.read_file_mb_s << " MB/s, write_bvh " << r.write_file_mb_s << " MB/s");
}

TEST_CASE("bvh reader: numbers are correctly rounded (equal strtod)") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> unit(-1, 1);
    const char* formats[] = {"%.4f", "%.6f", "%.15g", "%.17g", "%.3e", "%.16e", "%.0f", "%.10f", "%.20f"};
    std::string text = replace(kGood, "Frames: 2", "Frames: 1");
    text = text.substr(0, text.find("1 2 3 30"));
    for (int i = 0; i < 3000; ++i) {
        std::string line;
        std::vector<double> expected;
        char buf[128];
        for (int k = 0; k < 9; ++k) {
            double x = unit(rng) * std::pow(10.0, static_cast<int>(rng() % 24) - 10);
            std::snprintf(buf, sizeof buf, formats[(i + k) % 9], x);
            expected.push_back(std::strtod(buf, nullptr));
            line += (k ? " " : "") + std::string(buf);
        }
        auto r = parse_bvh(text + line + "\n", "t.bvh");
        REQUIRE(r.motion.values.size() == 9);
        for (int k = 0; k < 9; ++k)
            CHECK_MESSAGE(r.motion.values[static_cast<std::size_t>(k)] == expected[static_cast<std::size_t>(k)], line);
    }
}
