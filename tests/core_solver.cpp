// The angle solver against the golden angles of the published method.
#include "test_util.hpp"

#include "formats/csv/angles_csv.hpp"
#include "formats/leap/leap_recording.hpp"
#include "solve/angles.hpp"
#include "solve/solver.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <sstream>

using namespace rosemotion;

namespace {

struct GoldenRow {
    int frame;
    double time;
    std::string joint;
    double v[3];
};

std::vector<GoldenRow> read_golden(const std::string& path) {
    std::istringstream in(read_file(path));
    std::string line;
    std::getline(in, line);
    REQUIRE(line == "frame,time_s,joint,x_deg,y_deg,z_deg");
    std::vector<GoldenRow> rows;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        GoldenRow r{};
        std::istringstream ls(line);
        std::string cell;
        std::getline(ls, cell, ',');
        r.frame = std::stoi(cell);
        std::getline(ls, cell, ',');
        r.time = std::stod(cell);
        std::getline(ls, r.joint, ',');
        for (double& x : r.v) {
            std::getline(ls, cell, ',');
            x = std::stod(cell);
        }
        rows.push_back(r);
    }
    return rows;
}

void check_golden(ReferenceMode mode, const std::string& golden_file) {
    Take take = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
    SolveOptions opt;
    opt.reference = mode;
    SolveResult r = solve(take, opt);
    auto rows = read_golden(testutil::data("golden/" + golden_file));
    REQUIRE(rows.size() == static_cast<std::size_t>(r.frames()) * kHandNodes);
    double worst = 0;
    std::string worst_at;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto& g = rows[i];
        int n = static_cast<int>(i % kHandNodes);
        REQUIRE(g.joint == r.skeleton.joints[static_cast<std::size_t>(n)].name);
        REQUIRE(g.frame == static_cast<int>(i / kHandNodes));
        CHECK(std::fabs(g.time - r.times_s[static_cast<std::size_t>(g.frame)]) < 1e-6);
        const double* a = r.angles(g.frame, n);
        for (int k = 0; k < 3; ++k) {
            double e = std::fabs(a[k] - g.v[k]);
            if (e > worst) {
                worst = e;
                worst_at = "frame " + std::to_string(g.frame) + " " + g.joint + " axis " + std::to_string(k);
            }
        }
    }
    INFO("worst error " << worst << " deg at " << worst_at);
    CHECK(worst <= 1e-6);
}

}  // namespace

TEST_CASE("golden angles: first-frame reference") {
    check_golden(ReferenceMode::FirstFrame, "pinch-57fps.first-frame.csv");
}

TEST_CASE("golden angles: AnyBody neutral-zero (horizontal) reference") {
    check_golden(ReferenceMode::AnyBodyHorizontal, "pinch-57fps.anybody-horizontal.csv");
}

TEST_CASE("fast solver agrees with the plain double implementation") {
    Take take = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
    for (auto mode : {ReferenceMode::FirstFrame, ReferenceMode::AnyBodyHorizontal, ReferenceMode::AnyBodyVertical}) {
        SolveOptions opt;
        opt.reference = mode;
        HandTrack track = extract_hand_track(take, opt);
        auto A = reference_bases(track, mode);
        std::vector<double> fast, plain;
        solve_angles(track, A, fast);
        solve_angles_reference(track, A, plain);
        REQUIRE(fast.size() == plain.size());
        double worst = 0;
        for (std::size_t i = 0; i < fast.size(); ++i) worst = std::max(worst, std::fabs(fast[i] - plain[i]));
        INFO(to_string(mode) << " worst " << worst);
        CHECK(worst <= 1e-9);
    }
}

TEST_CASE("CSV table has the golden layout and values") {
    Take take = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
    SolveOptions opt;
    opt.reference = ReferenceMode::AnyBodyHorizontal;
    std::string csv = format_angles_csv(angles_of(solve(take, opt)));
    std::string golden = read_file(testutil::data("golden/pinch-57fps.anybody-horizontal.csv"));
    // Same header, rows, joints, times and decimals; values equal to the
    // printed precision (the 9th decimal may differ by one).
    std::istringstream a(csv), b(golden);
    std::string la, lb;
    int lines = 0, identical = 0;
    REQUIRE(std::getline(b, lb));
    REQUIRE(std::getline(a, la));
    CHECK(la == lb);  // the header
    while (std::getline(b, lb)) {
        REQUIRE(std::getline(a, la));
        ++lines;
        // The golden frame column counts from 0 (as published), ours from 1
        // (docs/angles.md 6-7): compare the number, then the rest of the line.
        const std::size_t ca0 = la.find(','), cb0 = lb.find(',');
        REQUIRE(ca0 != std::string::npos);
        REQUIRE(cb0 != std::string::npos);
        CHECK(std::stoi(la.substr(0, ca0)) == std::stoi(lb.substr(0, cb0)) + 1);
        la = "0" + la.substr(ca0);
        lb = "0" + lb.substr(cb0);
        identical += la == lb;
        if (la == lb) continue;
        std::istringstream ca(la), cb(lb);
        std::string xa, xb;
        for (int field = 0; field < 6; ++field) {
            REQUIRE(std::getline(ca, xa, ','));
            REQUIRE(std::getline(cb, xb, ','));
            if (field < 3) {
                CHECK(xa == xb);
            } else {
                CHECK(xa.size() - xa.find('.') == 10);
                CHECK(std::fabs(std::stod(xa) - std::stod(xb)) <= 1.001e-9);
            }
        }
    }
    CHECK_FALSE(std::getline(a, la));
    MESSAGE(identical << " of " << lines << " lines identical");
    CHECK(lines == 3591);
}
