// The rosemotion command line: subcommands, outputs, exit codes, and that a
// failed run leaves nothing half-written.
#include "test_util.hpp"

#include "formats/bvh/bvh_reader.hpp"
#include "formats/bvh/bvh_writer.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>

using testutil::run;
namespace fs = std::filesystem;

namespace {
const std::string kPinchLz = testutil::data("corpus/leap/pinch-57fps.json.lz");

int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}
}  // namespace

TEST_CASE("cli: --help on every subcommand") {
    for (std::vector<std::string> sub : {std::vector<std::string>{"info"},
                                         {"convert"},
                                         {"bench"},
                                         {"anybody"},
                                         {"anybody", "cut"},
                                         {"anybody", "run"},
                                         {"anybody", "results"},
                                         {"render"},
                                         {"bench", "render"}}) {
        std::vector<std::string> argv{testutil::exe()};
        argv.insert(argv.end(), sub.begin(), sub.end());
        argv.push_back("--help");
        auto r = run(argv);
        CAPTURE(sub.back());
        CHECK(r.exit_code == 0);
        CHECK(r.out.find("Usage") != std::string::npos);
    }
    auto r = run({testutil::exe()});
    CHECK(r.exit_code == 2);
    r = run({testutil::exe(), "frobnicate"});
    CHECK(r.exit_code == 2);
}

TEST_CASE("cli: info names format, frames, duration, rate, hands, joints and reconstructions") {
    auto r = run({testutil::exe(), "info", kPinchLz});
    REQUIRE(r.exit_code == 0);
    for (const char* s :
         {"formatVersion 2", "frames:     133", "duration:", "frame rate:", "hands:", "joints:", "arm:"})
        CHECK(r.out.find(s) != std::string::npos);
    r = run({testutil::exe(), "info", testutil::data("corpus/leap/grab.json.lz")});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("reconstructed") != std::string::npos);
    r = run({testutil::exe(), "info", testutil::data("corpus/bvh/odd_leapmotion_hello_world_frames_mismatch.bvh")});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("BVH") != std::string::npos);
    CHECK(r.out.find("warning") != std::string::npos);
}

TEST_CASE("cli: convert a recording to BVH and CSV with every option") {
    std::string dir = testutil::scratch_dir("cli-convert");
    auto r = run({testutil::exe(), "convert", kPinchLz, dir + "/a.bvh"});
    REQUIRE(r.exit_code == 0);
    auto bvh = rosemotion::read_bvh(dir + "/a.bvh");
    CHECK(bvh.motion.frames == 133);
    CHECK(bvh.motion.skeleton.find("RightHandIndex4") >= 0);

    r = run({testutil::exe(), "convert", kPinchLz, dir + "/a.csv", "--reference", "anybody-horizontal", "--range",
             "5:24", "--arm-estimate", "identity"});
    REQUIRE(r.exit_code == 0);
    std::string csv = rosemotion::read_file(dir + "/a.csv");
    CHECK(csv.rfind("frame,time_s,joint,x_deg,y_deg,z_deg\n", 0) == 0);
    CHECK(count_lines(csv) == 1 + 20 * 27);
    CHECK(csv.find("\n1,0.000000,Leap_Root,0.000000000,0.000000000,0.000000000\n") != std::string::npos);
    CHECK(csv.find("\n0,") == std::string::npos);  // frames count from 1 (docs/angles.md 6)
    CHECK(csv.find("\n20,") != std::string::npos);

    r = run({testutil::exe(), "convert", kPinchLz, dir + "/p.bvh", "--channels", "position", "--fps", "30", "--hand",
             "right", "--reference", "anybody-vertical"});
    REQUIRE(r.exit_code == 0);
    auto p = rosemotion::read_bvh(dir + "/p.bvh");
    CHECK(p.motion.frames < 133);
    CHECK(p.motion.frame_time_s == doctest::Approx(1.0 / 30));
    for (auto& j : p.motion.skeleton.joints)
        if (!j.end_site) CHECK(j.channels.size() == 6);

    // BVH in: any BVH converts to BVH and CSV with its stored angles.
    r = run({testutil::exe(), "convert", testutil::data("corpus/bvh/cmu_01_01_mb.bvh"), dir + "/cmu.csv", "--range",
             "1:3"});
    REQUIRE(r.exit_code == 0);
    auto cmu = rosemotion::read_bvh(testutil::data("corpus/bvh/cmu_01_01_mb.bvh"));
    std::size_t joints = cmu.motion.skeleton.joints.size();
    CHECK(count_lines(rosemotion::read_file(dir + "/cmu.csv")) == static_cast<int>(1 + 3 * joints));
    r = run({testutil::exe(), "convert", testutil::data("corpus/bvh/mocapbank_crlf.bvh"), dir + "/m.bvh"});
    REQUIRE(r.exit_code == 0);
    CHECK(rosemotion::read_file(dir + "/m.bvh").find('\r') == std::string::npos);
}

TEST_CASE("cli: bad usage and bad input exit 2 with a message and write nothing") {
    std::string dir = testutil::scratch_dir("cli-errors");
    struct Case {
        std::vector<std::string> args;
        std::string needle;
    };
    std::string broken = dir + "/broken.bvh";
    rosemotion::write_file_atomic(broken, "HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Yrotation\n");
    std::vector<Case> cases = {
        {{"convert", kPinchLz, dir + "/out.txt"}, ".glb or .gltf"},
        {{"convert", kPinchLz, dir + "/out.bvh", "--range", "9:3"}, "--range"},
        {{"convert", kPinchLz, dir + "/out.bvh", "--range", "200:300"}, "range"},
        {{"convert", kPinchLz, dir + "/out.bvh", "--reference", "sideways"}, "reference"},
        {{"convert", kPinchLz, dir + "/out.bvh", "--hand", "left"}, "no frame holds a left hand"},
        {{"convert", dir + "/missing.json", dir + "/out.bvh"}, "missing.json"},
        {{"convert", broken, dir + "/out.bvh"}, "broken.bvh:"},
        {{"info", broken}, "broken.bvh:"},
    };
    for (auto& c : cases) {
        std::vector<std::string> argv{testutil::exe()};
        argv.insert(argv.end(), c.args.begin(), c.args.end());
        auto r = run(argv);
        CAPTURE(c.args.back());
        CAPTURE(r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err.find(c.needle) != std::string::npos);
    }
    for (auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename() == "broken.bvh");
}

TEST_CASE("cli: an output that cannot be written exits 1 and leaves no temporary file") {
    std::string dir = testutil::scratch_dir("cli-unwritable");
    auto r = run({testutil::exe(), "convert", kPinchLz, dir + "/no/such/dir/out.bvh"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("out.bvh") != std::string::npos);
    // An existing output is replaced whole, never truncated by a failure.
    std::string target = dir + "/keep.csv";
    rosemotion::write_file_atomic(target, "previous\n");
    r = run({testutil::exe(), "convert", testutil::data("corpus/leap/pinch-57fps.json"), target, "--range", "500:600"});
    CHECK(r.exit_code == 2);
    CHECK(rosemotion::read_file(target) == "previous\n");
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
}
