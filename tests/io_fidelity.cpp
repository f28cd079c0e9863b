// Fidelity on real files (issue 13): one error form for every failure, BVH
// dialects read with a located warning, one frame numbering.
#include "test_util.hpp"

#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/bvh/bvh_reader.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using testutil::run;
namespace fs = std::filesystem;

namespace {
const std::string kPinchLz = testutil::data("corpus/leap/pinch-57fps.json.lz");

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

void spit(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
}

std::string replace_all(std::string s, const std::string& a, const std::string& b) {
    for (std::size_t p = s.find(a); p != std::string::npos; p = s.find(a, p + b.size())) s.replace(p, a.size(), b);
    return s;
}
}  // namespace

TEST_CASE("fidelity: every failure of the command line reads 'rosemotion: error: ...'") {
    const std::string dir = testutil::scratch_dir("fid-errors");
    const std::string x = testutil::exe();
    spit(dir + "/main.any", "Main = {};\n");
    struct Case {
        std::vector<std::string> argv;
        int status;
    };
    const std::vector<Case> cases = {
        {{x}, 2},
        {{x, "frobnicate"}, 2},
        {{x, "convert"}, 2},
        {{x, "convert", kPinchLz, dir + "/o.bvh", "--no-such-option"}, 2},
        {{x, "convert", kPinchLz, dir + "/o.xyz"}, 2},
        {{x, "convert", kPinchLz, dir + "/o.bvh", "--range", "5:2"}, 2},
        {{x, "convert", kPinchLz, dir + "/o.bvh", "--reference", "sideways"}, 2},
        {{x, "convert", kPinchLz, dir + "/o.bvh", "--unit-scale", "2"}, 2},
        {{x, "convert", dir + "/missing.json", dir + "/o.bvh"}, 2},
        {{x, "info", dir + "/missing.json"}, 2},
        {{x, "render", kPinchLz, "--out", dir + "/o.png", "--size", "big"}, 2},
        {{x, "render", kPinchLz, "--out", dir + "/o.png", "--frame", "0"}, 2},
        {{x, "bench", "render", "--size", "big"}, 2},
        {{x, "anybody", "cut", dir, "--range", "0:1"}, 2},
        {{x, "anybody", "run", "--main", dir + "/main.any", "--nstep", "many"}, 2},
        {{x, "anybody", "run", "--main", dir + "/main.any", "--range", "1:2"}, 2},
        {{x, "anybody", "run", "--main", dir + "/main.any", "--from", kPinchLz, "--files", dir}, 2},
        {{x, "record", "--source", "telepathy", "--out", dir + "/t.take"}, 2},
    };
    int good = 0;
    for (const Case& c : cases) {
        auto r = run(c.argv);
        std::string line;
        for (std::size_t i = 1; i < c.argv.size(); ++i) line += " " + c.argv[i];
        CAPTURE(line);
        CAPTURE(r.err);
        CHECK(r.exit_code == c.status);
        const bool form = r.err.rfind("rosemotion: error: ", 0) == 0 &&
                          r.err.find("rosemotion render:") == std::string::npos &&
                          r.err.find("rosemotion convert:") == std::string::npos;
        CHECK(form);
        good += form && r.exit_code == c.status;
        CHECK(!fs::exists(dir + "/o.bvh"));
    }
    std::printf("error style: %d of %zu failing command lines print 'rosemotion: error: ...' with the right status\n",
                good, cases.size());
}

TEST_CASE("fidelity: 'End Site<anything>' is read as End Site with a located warning") {
    // A corpus file with its end sites spelt "End Site4" (as in a public BVH
    // viewer's samples) reads as the original, with one warning per end site.
    const std::string src = testutil::data("corpus/bvh/cmu_01_01_mb.bvh");
    const std::string text = slurp(src);
    const std::string odd = replace_all(text, "End Site", "End Site4");
    REQUIRE(odd != text);
    auto a = rosemotion::parse_bvh(text, "cmu.bvh");
    auto b = rosemotion::parse_bvh(odd, "cmu-site4.bvh");
    REQUIRE(a.motion.skeleton.joints.size() == b.motion.skeleton.joints.size());
    int ends = 0;
    for (std::size_t j = 0; j < a.motion.skeleton.joints.size(); ++j) {
        CHECK(a.motion.skeleton.joints[j].name == b.motion.skeleton.joints[j].name);
        CHECK(a.motion.skeleton.joints[j].end_site == b.motion.skeleton.joints[j].end_site);
        ends += a.motion.skeleton.joints[j].end_site;
    }
    CHECK(a.motion.values == b.motion.values);
    REQUIRE(static_cast<int>(b.warnings.size()) == ends + static_cast<int>(a.warnings.size()));
    // Located: file:line of the first "End Site4".
    const std::size_t at = odd.find("End Site4");
    const int line = 1 + static_cast<int>(std::count(odd.begin(), odd.begin() + static_cast<long>(at), '\n'));
    CHECK(b.warnings[0].rfind("cmu-site4.bvh:" + std::to_string(line) + ": 'End Site4' read as 'End Site'", 0) == 0);
    std::printf("End Site4: %d end sites read, %zu warnings, first: %s\n", ends, b.warnings.size(),
                b.warnings[0].c_str());
    // Still refused: "End Sight", "End" alone.
    CHECK_THROWS_AS(rosemotion::parse_bvh(replace_all(text, "End Site", "End Sight"), "x.bvh"), rosemotion::InputError);
    // The command line prints the warning and converts.
    const std::string dir = testutil::scratch_dir("fid-endsite");
    spit(dir + "/odd.bvh", odd);
    auto r = run({testutil::exe(), "convert", dir + "/odd.bvh", dir + "/o.bvh"});
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("warning: " + dir + "/odd.bvh:" + std::to_string(line) + ": 'End Site4'") != std::string::npos);
}

TEST_CASE("fidelity: convert --range gives the frames of the whole conversion (= anybody cut), frames count from 1") {
    const std::string dir = testutil::scratch_dir("fid-range");
    for (const std::string& in : std::vector<std::string>{kPinchLz, testutil::data("corpus/leap/wave.json.lz")}) {
        const std::string whole = dir + "/whole", cut = dir + "/cut", ranged = dir + "/ranged";
        fs::remove_all(whole);
        fs::remove_all(cut);
        fs::remove_all(ranged);
        auto r = run({testutil::exe(), "convert", in, whole, "--to", "anybody"});
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        fs::copy(whole, cut);
        r = run({testutil::exe(), "anybody", "cut", cut, "--range", "40:60"});
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        r = run({testutil::exe(), "convert", in, ranged, "--to", "anybody", "--range", "40:60"});
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        int vectors = 0, equal = 0;
        for (const char* f :
             {"Finger1.any", "Finger2.any", "Finger5.any", "Wrist.any", "Elbow.any", "TimeSeries.any"}) {
            const auto a = rosemotion::read_anyscript(cut + "/" + f);
            const auto b = rosemotion::read_anyscript(ranged + "/" + f);
            for (const rosemotion::AnyItem* v : a.vectors()) {
                const rosemotion::AnyItem* w = b.find(v->name);
                REQUIRE(w);
                ++vectors;
                equal += v->value.spelling == w->value.spelling;
                CHECK_MESSAGE(v->value.spelling == w->value.spelling, f << " " << v->name);
            }
        }
        // FingerLength.any: lengths of the first accepted frame in both.
        CHECK(rosemotion::read_file(cut + "/FingerLength.any")
                  .substr(rosemotion::read_file(cut + "/FingerLength.any").find("DesignVar")) ==
              rosemotion::read_file(ranged + "/FingerLength.any")
                  .substr(rosemotion::read_file(ranged + "/FingerLength.any").find("DesignVar")));
        std::printf("%s: convert --range 40:60 vs anybody cut --range 40:60 of the whole: %d of %d vectors equal\n",
                    in.substr(in.rfind('/') + 1).c_str(), equal, vectors);
        // The CSV of the range: frames 1..21, the angles of frames 40..60 of the whole table.
        r = run({testutil::exe(), "convert", in, dir + "/w.csv"});
        REQUIRE(r.exit_code == 0);
        r = run({testutil::exe(), "convert", in, dir + "/r.csv", "--range", "40:60"});
        REQUIRE(r.exit_code == 0);
        std::istringstream w(slurp(dir + "/w.csv")), q(slurp(dir + "/r.csv"));
        std::string lw, lq;
        do std::getline(w, lw);  // the notes (# ...) and the header
        while (lw.rfind("#", 0) == 0);
        do std::getline(q, lq);
        while (lq.rfind("#", 0) == 0);
        for (int i = 0; i < 39 * 27; ++i) std::getline(w, lw);
        int rows = 0, same = 0, first = -1, last = -1;
        while (std::getline(q, lq)) {
            REQUIRE(std::getline(w, lw));
            const int fq = std::stoi(lq.substr(0, lq.find(','))), fw = std::stoi(lw.substr(0, lw.find(',')));
            if (first < 0) first = fq;
            last = fq;
            CHECK(fq == fw - 39);
            // joint and angles equal (time_s counts from the first written frame)
            const auto tail = [](const std::string& s) { return s.substr(s.find(',', s.find(',') + 1)); };
            same += tail(lq) == tail(lw);
            ++rows;
        }
        CHECK(same == rows);
        CHECK(first == 1);
        CHECK(last == 21);
        std::printf("%s: CSV --range 40:60: frames %d..%d, %d of %d rows equal to rows of frames 40..60 of the whole\n",
                    in.substr(in.rfind('/') + 1).c_str(), first, last, same, rows);
    }
}

TEST_CASE("fidelity: without arm data the wrist and elbow are not measured by default (--arm-estimate identity)") {
    const std::string dir = testutil::scratch_dir("fid-arm");
    auto r = run({testutil::exe(), "convert", kPinchLz, dir + "/n.csv"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    r = run({testutil::exe(), "convert", kPinchLz, dir + "/i.csv", "--arm-estimate", "identity"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    const std::string n = slurp(dir + "/n.csv"), i = slurp(dir + "/i.csv");
    CHECK(n.rfind("# no arm data in 133 of 133 frames", 0) == 0);
    CHECK(i.rfind("frame,time_s,joint", 0) == 0);
    int empty = 0, wrist_max = 0;
    std::istringstream in(n);
    std::string line;
    while (std::getline(in, line))
        empty += line.find(",RightHand,,,") != std::string::npos || line.find(",RightElbow,,,") != std::string::npos;
    std::istringstream iin(i);
    while (std::getline(iin, line))
        if (line.find(",RightHand,") != std::string::npos) {
            double x = 0, y = 0, z = 0;
            const std::string v = line.substr(line.find(",RightHand,") + 11);
            if (std::sscanf(v.c_str(), "%lf,%lf,%lf", &x, &y, &z) == 3)
                wrist_max = std::max(wrist_max, static_cast<int>(std::max({std::fabs(x), std::fabs(y), std::fabs(z)})));
        }
    CHECK(empty == 2 * 133);
    // Finger rows are the same in both tables.
    CHECK(n.find(",RightHandIndex2,") != std::string::npos);
    std::printf(
        "pinch-57fps (no arm data): default CSV leaves %d elbow/wrist rows empty; with --arm-estimate identity "
        "the wrist angles reach %d deg\n",
        empty, wrist_max);
}

TEST_CASE("fidelity: info says which hands of a BVH have fingers, --hand on a BVH is never ignored") {
    struct Case {
        const char* file;
        std::vector<std::string> says;
    };
    const std::vector<Case> cases = {
        {"rokoko_jesse_dance.bvh",
         {"left hand (LeftHand) with 5 finger chains", "right hand (RightHand) with 5 finger chains", "body skeleton"}},
        {"mixamo_20tab_freebvh.bvh",
         {"left hand (mixamorig:LeftHand) with 5 finger chains",
          "right hand (mixamorig:RightHand) with 5 finger chains"}},
        {"pymo_walk.bvh", {"left hand (LeftHand) with 1 finger chain", "right hand (RightHand) with 1 finger chain"}},
        {"cmu_01_01_mb.bvh", {"left hand (LeftHand) with 2 finger chains", "right hand (RightHand)"}},
        {"leapmotion_air_hand1.bvh", {"right hand (rHand) with 5 finger chains"}},
        {"odd_sl_shy_trailing_lines.bvh", {"left hand (lHand) without fingers"}},
        {"odd_animutils_frametime_18digits.bvh",
         {"right hand (R_hand_jnt) with 5 finger chains", "left hand (L_hand_jnt) with 5 finger chains"}},
    };
    for (const Case& c : cases) {
        auto r = run({testutil::exe(), "info", testutil::data(std::string("corpus/bvh/") + c.file)});
        REQUIRE(r.exit_code == 0);
        const std::string line =
            r.out.substr(r.out.find("hands:"), r.out.find('\n', r.out.find("hands:")) - r.out.find("hands:"));
        std::printf("%s: %s\n", c.file, line.c_str());
        CHECK(line.find("(27-node hand skeleton)") == std::string::npos);
        for (const std::string& s : c.says) CHECK_MESSAGE(line.find(s) != std::string::npos, c.file << ": " << s);
    }
    // A 27-node hand BVH written by us is still named as such.
    const std::string dir = testutil::scratch_dir("fid-bvh-hands");
    auto r = run({testutil::exe(), "convert", kPinchLz, dir + "/h.bvh"});
    REQUIRE(r.exit_code == 0);
    r = run({testutil::exe(), "info", dir + "/h.bvh"});
    CHECK(r.out.find("hands:      right (27-node hand skeleton)") != std::string::npos);
    // --hand on a BVH: the matching 27-node hand is fine, anything else is a clear error.
    r = run({testutil::exe(), "convert", dir + "/h.bvh", dir + "/h.csv", "--hand", "right"});
    CHECK(r.exit_code == 0);
    r = run({testutil::exe(), "convert", dir + "/h.bvh", dir + "/l.csv", "--hand", "left"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("--hand left: not the 27-node left hand skeleton") != std::string::npos);
    // A body's hand without finger chains to map (io_bvh_hands.cpp maps the others).
    r = run(
        {testutil::exe(), "convert", testutil::data("corpus/bvh/cmu_01_01_mb.bvh"), dir + "/b.csv", "--hand", "left"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("cannot be mapped onto the 27-node hand skeleton") != std::string::npos);
    CHECK(!fs::exists(dir + "/b.csv"));
    std::printf("--hand left on cmu_01_01_mb: %s", r.err.c_str());
}
