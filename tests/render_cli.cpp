// `rosemotion render` from the command line: every input kind, series and
// sheets, and clear errors (exit 2 for bad usage or input, 1 without OSMesa)
// that leave no file behind.
#include "render_support.hpp"
#include "test_util.hpp"

#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <stdlib.h>
#include <cstdlib>
#include <filesystem>

using namespace rosemotion::render;
using testutil::run;
namespace fs = std::filesystem;

namespace {
const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");

testutil::RunResult render(std::vector<std::string> args) {
    std::vector<std::string> argv{testutil::exe(), "render"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(argv);
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }
}  // namespace

TEST_CASE("render cli: every input kind draws (recording .json and .json.lz, BVH body, BVH hand we wrote)") {
    std::string dir = testutil::scratch_dir("render-cli-kinds");
    auto conv = run({testutil::exe(), "convert", kPinch, dir + "/pinch.bvh"});
    REQUIRE(conv.exit_code == 0);
    const std::vector<std::string> inputs = {kPinch,
                                             testutil::data("corpus/leap/pinch-57fps.json"),
                                             testutil::data("corpus/leap/grab.json.lz"),
                                             testutil::data("corpus/bvh/pymo_walk.bvh"),
                                             testutil::data("corpus/bvh/leapmotion_air_hand1.bvh"),
                                             dir + "/pinch.bvh"};
    int i = 0;
    for (const auto& in : inputs) {
        CAPTURE(in);
        std::string out = dir + "/" + std::to_string(i++) + ".png";
        auto r = render({in, "--frame", "3", "--size", "96x64", "--out", out});
        CHECK(r.exit_code == 0);
        CHECK(contains(r.out, "frame 3"));
        Image img = read_png(out);
        CHECK(img.width == 96);
        CHECK(img.height == 64);
        // Something besides the background was drawn: a saturated pixel.
        int coloured = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) {
                const auto* p = img.pixel(x, y);
                int mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
                coloured += mx - mn > 60;
            }
        CHECK(coloured > 20);
    }
    // The recording and the BVH written from it frame the same hand: the
    // pictures agree except where the BVH draws the (estimated) forearm.
    auto a = render({kPinch, "--frame", "50", "--size", "160x120", "--out", dir + "/take.png", "--no-grid"});
    auto b = render({dir + "/pinch.bvh", "--frame", "50", "--size", "160x120", "--out", dir + "/bvh.png", "--no-grid"});
    REQUIRE(a.exit_code == 0);
    REQUIRE(b.exit_code == 0);
    ImageDiff d = compare_images(read_png(dir + "/take.png"), read_png(dir + "/bvh.png"), 40);
    CHECK(d.differing_fraction() < 0.08);
}

TEST_CASE("render cli: --frames writes a numbered series, --time picks the nearest frame") {
    std::string dir = testutil::scratch_dir("render-cli-series");
    auto r = render({kPinch, "--frames", "5:17:4", "--size", "64x48", "--out", dir + "/series"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    std::vector<std::string> names;
    for (auto& p : testutil::list_dir(dir + "/series")) names.push_back(fs::path(p).filename().string());
    CHECK(names ==
          std::vector<std::string>{"frame_000005.png", "frame_000009.png", "frame_000013.png", "frame_000017.png"});
    // Frame 60 is at 1.041 s in this recording.
    r = render({kPinch, "--time", "1.04", "--size", "64x48", "--out", dir + "/t.png"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    CHECK(contains(r.out, "frame 60 (1.041 s)"));
    auto f = render({kPinch, "--frame", "60", "--size", "64x48", "--out", dir + "/f.png"});
    REQUIRE_MESSAGE(f.exit_code == 0, f.err);
    CHECK(rosemotion::read_file(dir + "/t.png") == rosemotion::read_file(dir + "/f.png"));
}

TEST_CASE("render cli: a contact sheet has the cells and captions it says") {
    std::string dir = testutil::scratch_dir("render-cli-sheet");
    auto r = render({kPinch, "--sheet", "4x2", "--frames", "11:40", "--size", "100x80", "--out", dir + "/s.png"});
    REQUIRE(r.exit_code == 0);
    CHECK(contains(r.out, "contact sheet of 8 frames"));
    Image img = read_png(dir + "/s.png");
    CHECK(img.width > 4 * 100);
    CHECK(img.height > 2 * 80);
    // Fewer frames than cells: one cell per frame.
    r = render({kPinch, "--sheet", "5x5", "--frames", "1:3", "--size", "64x48", "--out", dir + "/few.png"});
    REQUIRE(r.exit_code == 0);
    CHECK(contains(r.out, "contact sheet of 3 frames"));
}

TEST_CASE("render cli: bad usage and bad input are exit 2 with a clear message, and write nothing") {
    std::string dir = testutil::scratch_dir("render-cli-errors");
    std::string out = dir + "/x.png";
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{kPinch, "--frame", "0", "--out", out}, "--frame 0 is out of range: the input has 133 frames (1..133)"},
        {{kPinch, "--frame", "134", "--out", out}, "--frame 134 is out of range"},
        {{kPinch, "--time", "9", "--out", out}, "--time 9 s is outside the input (0 .. 2.350136 s)"},
        {{kPinch, "--time", "-1", "--out", out}, "outside the input"},
        {{kPinch, "--frame", "1", "--size", "10x10", "--out", out}, "--size 10x10: expected WxH, each 16..8192"},
        {{kPinch, "--frame", "1", "--size", "wide", "--out", out}, "--size wide"},
        {{kPinch, "--sheet", "0x3", "--out", out}, "--sheet 0x3: expected CxR"},
        {{kPinch, "--sheet", "2x2", "--frames", "1:9:2", "--out", out}, "give no STEP"},
        {{kPinch, "--frames", "9:3", "--out", dir}, "--frames 9:3: expected A:B"},
        {{kPinch, "--frames", "1:500", "--out", dir}, "goes past the end"},
        {{kPinch, "--out", out}, "choose what to draw"},
        {{kPinch, "--frame", "1", "--time", "0", "--out", out}, "exclude each other"},
        {{kPinch, "--frame", "1", "--view", "diagonal", "--out", out},
         "--view diagonal: expected front, side, top or sensor"},
        {{kPinch, "--frame", "1", "--camera", "10", "--out", out}, "--camera 10: expected AZ,EL[,DIST]"},
        {{kPinch, "--frame", "1", "--camera", "0,95", "--out", out}, "elevation -90..90"},
        {{kPinch, "--frame", "1", "--reference", "anybody", "--out", out}, "add --ghost reference"},
        {{kPinch, "--frame", "1", "--trail", "RightHandIndex9", "--out", out},
         "--trail RightHandIndex9: no joint of that name"},
        {{testutil::data("corpus/bvh/pymo_walk.bvh"), "--frame", "1", "--ghost", "reference", "--reference",
          "first-frame", "--out", out},
         "applies to Leap recordings"},
        {{testutil::data("corpus/bvh/pymo_walk.bvh"), "--frame", "1", "--ghost", dir + "/missing.bvh", "--out", out},
         "missing.bvh"},
        {{dir + "/nothing.json", "--frame", "1", "--out", out}, "nothing.json"},
    };
    for (const auto& c : cases) {
        CAPTURE(c.args);
        auto r = render(c.args);
        CAPTURE(r.err);
        CHECK(r.exit_code == 2);
        CHECK(contains(r.err, c.message));
    }
    CHECK(testutil::list_dir(dir).empty());
    // --frames into a path that is a file.
    rosemotion::write_file_atomic(dir + "/file", "x");
    auto r = render({kPinch, "--frames", "1:2", "--out", dir + "/file"});
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, "is not a folder"));
}

TEST_CASE("render cli: an unwritable output fails without leaving a partial file") {
    std::string dir = testutil::scratch_dir("render-cli-unwritable");
    auto r = render({kPinch, "--frame", "1", "--size", "64x48", "--out", dir + "/no/such/folder/x.png"});
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "no/such/folder/x.png"));
    CHECK(testutil::list_dir(dir).empty());
}

TEST_CASE("render cli: a frame series that fails removes the frames and folders it created") {
    // docs/reliability.md 3: what a failed series created is removed; what
    // was there before stays (a frame it replaced holds the new picture).
    // A short folder: the message naming the frame goes to a stderr file
    // under the same 200-byte file limit, so a long scratch path would cut
    // it off before "File too large".
    char tmpl[] = "/tmp/rm-series-XXXXXX";
    REQUIRE(::mkdtemp(tmpl) != nullptr);
    const std::string dir = tmpl;
    struct Remove {
        std::string d;
        ~Remove() {
            std::error_code ec;
            fs::remove_all(d, ec);
        }
    } remove_after{dir};
    auto names_in = [](const std::string& d) {
        std::vector<std::string> v;
        for (auto& p : testutil::list_dir(d)) v.push_back(fs::path(p).filename().string());
        return v;
    };
    // A full disk at the first frame, into a new nested folder: no folder left.
    auto r = testutil::run_with_file_limit(
        {testutil::exe(), "render", kPinch, "--frames", "1:6", "--size", "64x48", "--out", dir + "/new/series"}, 200);
    CAPTURE(r.err);
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "File too large"));
    CHECK(testutil::list_dir(dir).empty());

    // Frames 1-3 written, then frame 4 cannot replace what is there (a folder
    // of that name): 1 and 3 are removed, the old frame 2 and the rest stay.
    const std::string old = dir + "/old";
    fs::create_directories(old + "/frame_000004.png");
    rosemotion::write_file_atomic(old + "/frame_000002.png", "old");
    rosemotion::write_file_atomic(old + "/notes.txt", "mine");
    r = render({kPinch, "--frames", "1:6", "--size", "64x48", "--out", old});
    CAPTURE(r.err);
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "frame_000004.png"));
    CHECK(names_in(old) == std::vector<std::string>{"frame_000002.png", "frame_000004.png", "notes.txt"});
    CHECK(read_png(old + "/frame_000002.png").width == 64);
    CHECK(rosemotion::read_file(old + "/notes.txt") == "mine");

    // Without the obstacle the same series is written whole.
    fs::remove(old + "/frame_000004.png");
    r = render({kPinch, "--frames", "1:6", "--size", "64x48", "--out", old});
    CHECK(r.exit_code == 0);
    CHECK(names_in(old) == std::vector<std::string>{"frame_000001.png", "frame_000002.png", "frame_000003.png",
                                                    "frame_000004.png", "frame_000005.png", "frame_000006.png",
                                                    "notes.txt"});

    // A contact sheet on a full disk: the old sheet unchanged, nothing else.
    const std::string sheets = dir + "/sheets";
    fs::create_directories(sheets);
    rosemotion::write_file_atomic(sheets + "/s.png", "old");
    r = testutil::run_with_file_limit(
        {testutil::exe(), "render", kPinch, "--sheet", "2x2", "--size", "64x48", "--out", sheets + "/s.png"}, 200);
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "File too large"));
    CHECK(names_in(sheets) == std::vector<std::string>{"s.png"});
    CHECK(rosemotion::read_file(sheets + "/s.png") == "old");
}

TEST_CASE("render cli: without OSMesa the message says what to install, and other commands still run") {
    setenv("ROSEMOTION_OSMESA", "/nonexistent/libOSMesa.so.8", 1);
    std::string dir = testutil::scratch_dir("render-cli-no-osmesa");
    auto r = render({kPinch, "--frame", "1", "--out", dir + "/x.png"});
    auto info = run({testutil::exe(), "info", kPinch});
    unsetenv("ROSEMOTION_OSMESA");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "cannot load the OSMesa library /nonexistent/libOSMesa.so.8"));
    CHECK(contains(r.err, "libosmesa6"));
    CHECK(testutil::list_dir(dir).empty());
    CHECK(info.exit_code == 0);
}

TEST_CASE("render cli: --filter draws the filtered take, as a take converted with the same filter draws") {
    // The filter moves the joints by up to a few mm: the picture of a frame
    // changes; a take written by convert with the same options holds the
    // same frames (at float32) and draws the same picture.
    const std::string dir = testutil::scratch_dir("render-cli-filter");
    auto conv = run({testutil::exe(), "convert", kPinch, dir + "/filtered.take", "--filter", "butterworth:1"});
    REQUIRE_MESSAGE(conv.exit_code == 0, conv.err);
    const std::vector<std::string> common{"--frame", "60", "--size", "320x240", "--no-grid"};
    auto draw = [&](std::vector<std::string> args, const std::string& out) {
        args.insert(args.end(), common.begin(), common.end());
        args.push_back("--out");
        args.push_back(dir + "/" + out);
        auto r = render(args);
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        return read_png(dir + "/" + out);
    };
    const Image filtered = draw({kPinch, "--filter", "butterworth:1"}, "filtered.png");
    const Image resampled = draw({kPinch, "--resample", "57.6302"}, "resampled.png");  // the same frame times
    const Image from_take = draw({dir + "/filtered.take"}, "take.png");
    const ImageDiff raw = compare_images(filtered, resampled, 10);
    const ImageDiff same = compare_images(filtered, from_take, 10);
    MESSAGE("filtered vs unfiltered: " << raw.differing_fraction() * 100
                                       << " % of pixels differ; vs the converted take: "
                                       << same.differing_fraction() * 100 << " %");
    CHECK(raw.differing_fraction() > 0.005);
    CHECK(same.differing_fraction() < 0.0005);
}
