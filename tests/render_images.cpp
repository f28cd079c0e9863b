// Image baselines: `rosemotion render` of real recordings and BVH files at a
// small fixed size, compared with tests/baselines (render_support.hpp says
// how, and how to accept a new picture).
#include "render_support.hpp"
#include "test_util.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>

using namespace rosemotion::render;
using testutil::run;

namespace {

// Renders with the CLI into the scratch folder and checks the baseline.
void render_and_check(const std::string& name, std::vector<std::string> args) {
    std::string dir = testutil::scratch_dir("render-" + name);
    std::string out = dir + "/" + name + ".png";
    std::vector<std::string> argv{testutil::exe(), "render"};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--out", out, "--quiet"});
    auto r = run(argv);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    auto c = rendertest::check_baseline(name, read_png(out));
    INFO(c.message);
    CHECK(c.ok);
    MESSAGE(c.message);
}

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");
const std::string kSplay = testutil::data("corpus/leap/HandSplay-110fps.json.lz");

}  // namespace

TEST_CASE("render image: pinch_front") {
    render_and_check("pinch_front", {kPinch, "--frame", "60", "--size", "320x240"});
}

TEST_CASE("render image: pinch_top_ghost_trail_labels") {
    render_and_check("pinch_top_ghost_trail_labels",
                     {kPinch, "--frame", "100", "--size", "320x240", "--view", "top", "--ghost", "reference", "--trail",
                      "RightHandIndex4_Nub", "--labels"});
}

TEST_CASE("render image: splay_sensor") {
    render_and_check("splay_sensor", {kSplay, "--time", "0.3", "--size", "320x240", "--view", "sensor"});
}

TEST_CASE("render image: pinch_side_anybody_ghost") {
    render_and_check("pinch_side_anybody_ghost", {kPinch, "--frame", "30", "--size", "320x240", "--view", "side",
                                                  "--ghost", "reference", "--reference", "anybody-horizontal"});
}

TEST_CASE("render image: cmu_walk_camera") {
    render_and_check("cmu_walk_camera", {testutil::data("corpus/bvh/cmu_01_01_mb.bvh"), "--frame", "200", "--size",
                                         "320x240", "--camera", "35,20"});
}

TEST_CASE("render image: pinch_sheet") {
    render_and_check("pinch_sheet", {kPinch, "--sheet", "3x2", "--size", "160x120"});
}

TEST_CASE("render: the same command gives the same bytes") {
    std::string dir = testutil::scratch_dir("render-determinism");
    for (const char* name : {"a.png", "b.png"}) {
        auto r = run({testutil::exe(), "render", kPinch, "--frame", "77", "--size", "200x150", "--ghost", "reference",
                      "--trail", "RightHandThumb4_Nub", "--labels", "--caption", "--out", dir + "/" + name});
        REQUIRE(r.exit_code == 0);
    }
    CHECK(rosemotion::read_file(dir + "/a.png") == rosemotion::read_file(dir + "/b.png"));
}

TEST_CASE("render image: a changed picture fails the baseline check and leaves actual and diff pictures") {
    // Never accept here: this picture is wrong on purpose.
    const char* accept = std::getenv("ROSEMOTION_ACCEPT_IMAGES");
    std::string saved = accept ? accept : "";
    unsetenv("ROSEMOTION_ACCEPT_IMAGES");
    Image img = read_png(std::string(ROSEMOTION_BASELINES) + "/pinch_front.png");
    auto same = rendertest::check_baseline("pinch_front", img);
    CHECK(same.ok);
    for (int y = 100; y < 130; ++y)  // a 30 x 30 square: 1.2 % of a 320 x 240 picture
        for (int x = 10; x < 40; ++x) {
            auto* p = img.pixel(x, y);
            p[0] = 0, p[1] = 0, p[2] = 0;
        }
    auto c = rendertest::check_baseline("pinch_front", img);
    if (!saved.empty()) setenv("ROSEMOTION_ACCEPT_IMAGES", saved.c_str(), 1);
    CHECK(!c.ok);
    const std::string actual = std::string(ROSEMOTION_IMAGE_OUT) + "/pinch_front.actual.png";
    const std::string diff = std::string(ROSEMOTION_IMAGE_OUT) + "/pinch_front.diff.png";
    CHECK(c.message.find(actual) != std::string::npos);
    CHECK(c.message.find(diff) != std::string::npos);
    REQUIRE(std::filesystem::exists(diff));
    Image d = read_png(diff);
    const auto* m = d.pixel(20, 110);
    CHECK((m[0] == 255 && m[1] == 0 && m[2] == 255));  // differing pixels are magenta
    CHECK(read_png(actual).pixel(20, 110)[0] == 0);
    std::filesystem::remove(actual);
    std::filesystem::remove(diff);
}
