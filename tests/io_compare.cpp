// `rosemotion compare` (docs/report.md 3): a known case built from the
// synthetic hand (its index finger filmed from the side, tracked with 1 px
// noise, exported as a Tracker table with a known time offset), and bad
// reference files.
#include "test_util.hpp"

#include "formats/take/take_file.hpp"
#include "solve/angles.hpp"
#include "solve/solver.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

using testutil::run;
namespace fs = std::filesystem;

namespace {

constexpr double kVideoFps = 30;   // the "video" Tracker tracked
constexpr double kOffsetS = 1.25;  // the video starts 1.25 s into the take (150 take frames)
constexpr double kPxPerMm = 4;     // side camera: 1920 px over 480 mm
constexpr int kVideoFrames = 600;  // 20 s of video
constexpr int kTakeRate = 120;

struct Point {
    double x, y;
};

// Orthographic side camera looking along -x: image x = -z, image y = +y
// (Tracker's y points up), pixels.
Point project(const rosemotion::Vec3& p) { return {-p.z * kPxPerMm + 960, p.y * kPxPerMm}; }

// Flexion at B: 180 - the angle between B->A and B->C, degrees.
double flexion(Point a, Point b, Point c) {
    const double ax = a.x - b.x, ay = a.y - b.y, cx = c.x - b.x, cy = c.y - b.y;
    return 180.0 - std::atan2(std::abs(ax * cy - ay * cx), ax * cx + ay * cy) * 180.0 / M_PI;
}

struct KnownCase {
    std::string take, table;
    double noise_rms_deg = 0;    // RMS of (noisy - clean) flexion: the noise's effect on the angle
    double direct_rmse_deg = 0;  // ours - noisy reference at the exact frames (no resampling, known offset)
};

KnownCase build_known_case(const std::string& dir) {
    KnownCase k;
    k.take = dir + "/ours.take";
    auto r = run({testutil::exe(), "record", "--source", "synthetic:mix", "--rate", std::to_string(kTakeRate),
                  "--as-fast-as-possible", "--duration", "24", "--hand", "right", "--quiet", "--out", k.take});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    const auto store = rosemotion::read_frame_store(k.take);
    const rosemotion::SolveResult solved = rosemotion::solve(store->take(), {});
    const rosemotion::JointAngles angles = rosemotion::angles_of(solved);
    int pip = -1;
    for (std::size_t j = 0; j < angles.joints.size(); ++j)
        if (angles.joints[j] == "RightHandIndex3") pip = static_cast<int>(j);
    REQUIRE(pip >= 0);
    std::mt19937 rng(16);
    std::normal_distribution<double> px(0.0, 1.0);
    std::string table = "index finger, side camera (A: MCP, B: PIP, C: DIP)\nt,xA,yA,xB,yB,xC,yC\n";
    double noise2 = 0, diff2 = 0;
    for (int v = 0; v < kVideoFrames; ++v) {
        const int f = v * (kTakeRate / static_cast<int>(kVideoFps)) + static_cast<int>(kOffsetS * kTakeRate);
        REQUIRE(f < store->frames());
        const rosemotion::Hand h = store->hand(f, 0);
        const auto& index = h.digits[1];
        Point clean[3] = {project(index.bones[1].prev_joint), project(index.bones[2].prev_joint),
                          project(index.bones[2].next_joint)};
        Point noisy[3];
        for (int i = 0; i < 3; ++i) noisy[i] = {clean[i].x + px(rng), clean[i].y + px(rng)};
        const double a_clean = flexion(clean[0], clean[1], clean[2]), a_noisy = flexion(noisy[0], noisy[1], noisy[2]);
        noise2 += (a_noisy - a_clean) * (a_noisy - a_clean);
        const double ours = -angles.at(f, pip)[0];  // flexion = -X (docs/anyscript.md)
        diff2 += (ours - a_noisy) * (ours - a_noisy);
        char row[200];
        std::snprintf(row, sizeof row, "%.6f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", v / kVideoFps, noisy[0].x, noisy[0].y,
                      noisy[1].x, noisy[1].y, noisy[2].x, noisy[2].y);
        table += row;
    }
    k.noise_rms_deg = std::sqrt(noise2 / kVideoFrames);
    k.direct_rmse_deg = std::sqrt(diff2 / kVideoFrames);
    k.table = dir + "/tracker.csv";
    rosemotion::write_file_atomic(k.table, table);
    return k;
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(rosemotion::read_file(path)); }

}  // namespace

TEST_CASE("compare: a Tracker table of the synthetic index finger gives back the offset and the RMSE") {
    const std::string dir = testutil::scratch_dir("compare");
    const KnownCase k = build_known_case(dir);
    INFO("noise effect " << k.noise_rms_deg << " deg, direct RMSE " << k.direct_rmse_deg << " deg");
    MESSAGE("noise effect " << k.noise_rms_deg << " deg, direct RMSE " << k.direct_rmse_deg << " deg");
    CHECK(k.noise_rms_deg > 0.3);  // 1 px on ~90 px bones: the noise is visible in the angle
    auto r = run({testutil::exe(), "compare", k.take, k.table, "--out", dir + "/out"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    const nlohmann::json j = read_json(dir + "/out/compare.json");
    INFO(r.out);
    MESSAGE("compare: offset " << j["offset_s"].get<double>() << " s, RMSE " << j["rmse_deg"].get<double>() << " deg");
    // The offset to one frame of the take.
    CHECK(std::abs(j["offset_s"].get<double>() - kOffsetS) <= 1.0 / kTakeRate);
    CHECK(j["offset_method"] == "cross-correlation");
    // The RMSE to within 10 % of the noise's effect of the directly computed one.
    CHECK(std::abs(j["rmse_deg"].get<double>() - k.direct_rmse_deg) <= 0.1 * k.noise_rms_deg);
    CHECK(j["samples"].get<int>() >= kVideoFrames - 2);
    CHECK(j["correlation"].get<double>() > 0.99);
    // Bland-Altman limits around the bias.
    const double bias = j["bias_deg"], sd = j["sd_deg"];
    CHECK(j["limits_of_agreement_deg"][0].get<double>() == doctest::Approx(bias - 1.96 * sd));
    CHECK(j["limits_of_agreement_deg"][1].get<double>() == doctest::Approx(bias + 1.96 * sd));
    for (const char* f :
         {"compare.txt", "aligned.csv", "curves.svg", "curves.png", "bland_altman.svg", "bland_altman.png"})
        CHECK_MESSAGE(fs::file_size(dir + "/out/" + f) > 200, f);
    CHECK(r.out.find("offset:      +1.2") != std::string::npos);

    // --offset takes the given offset instead of searching: the same figures.
    auto g = run({testutil::exe(), "compare", k.take, k.table, "--offset", "1.25", "--out", dir + "/given"});
    REQUIRE_MESSAGE(g.exit_code == 0, g.err);
    const nlohmann::json jg = read_json(dir + "/given/compare.json");
    CHECK(jg["offset_method"] == "given");
    CHECK(jg["rmse_deg"].get<double>() == doctest::Approx(k.direct_rmse_deg).epsilon(1e-3));
    // A wrong offset is worse.
    auto w = run({testutil::exe(), "compare", k.take, k.table, "--offset", "1.6", "--out", dir + "/wrong"});
    REQUIRE_MESSAGE(w.exit_code == 0, w.err);
    CHECK(read_json(dir + "/wrong/compare.json")["rmse_deg"].get<double>() > 2 * k.direct_rmse_deg);
}

TEST_CASE("compare: bad reference tables and unknown joints are bad input naming file and line") {
    const std::string dir = testutil::scratch_dir("compare-bad");
    const std::string take = dir + "/ours.take";
    REQUIRE(run({testutil::exe(), "record", "--source", "synthetic:fist", "--as-fast-as-possible", "--duration", "3",
                 "--hand", "right", "--quiet", "--out", take})
                .exit_code == 0);
    auto write = [&](const std::string& name, const std::string& text) {
        rosemotion::write_file_atomic(dir + "/" + name, text);
        return dir + "/" + name;
    };
    const std::string broken =
        write("broken.csv", "mass A\nt,x,y,x,y,x,y\n0,1,2,3,4,5,6\n0.033,1,2,3,4,5,6\n0.067,1,2,x3,4,5,6\n");
    auto r = run({testutil::exe(), "compare", take, broken, "--out", dir + "/o1"});
    CHECK(r.exit_code == 2);
    CHECK_MESSAGE(r.err.find(broken + ":5:") != std::string::npos, r.err);
    CHECK(r.err.find("'x3' is not a number") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/o1"));

    const std::string backwards = write("backwards.csv", "time,angle\n0,1\n0.5,2\n0.4,3\n");
    r = run({testutil::exe(), "compare", take, backwards, "--out", dir + "/o2"});
    CHECK(r.exit_code == 2);
    CHECK_MESSAGE(r.err.find(backwards + ":4:") != std::string::npos, r.err);

    const std::string short_row = write("short.csv", "t,x,y,x,y,x,y\n0,1,2,3,4,5,6\n0.1,1,2,3\n");
    r = run({testutil::exe(), "compare", take, short_row, "--out", dir + "/o3"});
    CHECK(r.exit_code == 2);
    CHECK_MESSAGE(r.err.find(short_row + ":3:") != std::string::npos, r.err);

    const std::string good = write("good.csv", "time,angle\n0,1\n0.5,2\n1.0,3\n1.5,2\n2,1\n2.5,0\n");
    r = run({testutil::exe(), "compare", take, good, "--joint", "RightHandIndex9", "--out", dir + "/o4"});
    CHECK(r.exit_code == 2);
    CHECK_MESSAGE(r.err.find(take + ": no joint 'RightHandIndex9'") != std::string::npos, r.err);
    CHECK(r.err.find("RightHandIndex3") != std::string::npos);  // the names there are
    CHECK_FALSE(fs::exists(dir + "/o4"));

    r = run({testutil::exe(), "compare", take, dir + "/missing.csv", "--out", dir + "/o5"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("missing.csv") != std::string::npos);
}
