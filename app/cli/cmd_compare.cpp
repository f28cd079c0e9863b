// `rosemotion compare`: our joint angle against another system's measurement
// (docs/report.md 3). The maths and files are the engine's (report/).
#include "commands.hpp"

#include "report/compare.hpp"
#include "report/compare_plots.hpp"
#include "util/error.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace rosemotion::app {

namespace {

struct CompareArgs {
    std::string ours, ref, out, joint = "RightHandIndex3", axis = "x";
    double offset_s = 0, max_offset_s = 0;
    bool offset_given = false, raw = false, quiet = false;
};

int run_compare(const CompareArgs& a) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(a.out, ec) && !fs::is_directory(a.out, ec)) {
        print_error("--out %s exists and is not a folder (compare writes its files into a folder)", a.out.c_str());
        return 2;
    }
    const int axis = a.axis == "x" ? 0 : a.axis == "y" ? 1 : 2;
    const report::AngleSeries ours = report::load_angle_series(a.ours, a.joint, axis, !a.raw);
    const report::AngleSeries ref = report::load_angle_series(a.ref, a.joint, axis, !a.raw);
    report::CompareOptions opt;
    if (a.offset_given) opt.offset_s = a.offset_s;
    opt.max_offset_s = a.max_offset_s;
    report::CompareResult r;
    try {
        r = report::compare_series(ours, ref, opt);
    } catch (const std::invalid_argument& e) {
        throw InputError(a.ref, std::string("cannot compare with ") + a.ours + ": " + e.what());
    }
    report::write_compare_dir(a.out, r, ours, ref);
    if (!a.quiet) {
        std::fputs(report::compare_text(r, ours, ref).c_str(), stdout);
        std::printf(
            "written:     %s/ (compare.txt, compare.json, aligned.csv, curves.svg/.png, "
            "bland_altman.svg/.png)\n",
            a.out.c_str());
    }
    return 0;
}

}  // namespace

void add_compare_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand(
        "compare",
        "Compare a joint angle with another system's measurement of the same movement (Tracker table, "
        "time,angle CSV, or another take): offset, bias, RMSE, Bland-Altman limits, plots");
    auto a = std::make_shared<CompareArgs>();
    cmd->add_option("OURS", a->ours, "take, Leap recording, BVH, edit or angle CSV (rosemotion convert ... .csv)")
        ->required();
    cmd->add_option("REF", a->ref,
                    "the reference: a Tracker data table (t and x, y of three points A, B, C: the flexion at B), "
                    "a CSV of time (s) and angle (degrees), or another take, recording, BVH or angle CSV")
        ->required();
    cmd->add_option("--joint", a->joint,
                    "joint of OURS (and of REF when it is a take, BVH or angle CSV): a node name "
                    "such as RightHandIndex3 (the index PIP) or Index3")
        ->capture_default_str();
    cmd->add_option("--axis", a->axis, "rotation axis of the joint's angle (x: flexion)")
        ->check(CLI::IsMember({"x", "y", "z"}))
        ->capture_default_str();
    auto* off = cmd->add_option("--offset", a->offset_s,
                                "time offset S in seconds (reference time + S = OURS time) instead of the "
                                "cross-correlation search");
    cmd->add_option("--max-offset", a->max_offset_s,
                    "search offsets up to +-S seconds only (default: any offset that "
                    "leaves half the shorter series overlapping)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--raw", a->raw,
                  "the X angle as in the angle tables (default: finger and wrist X negated to read flexion as "
                  "positive, as a goniometer or Tracker does)");
    cmd->add_option("--out", a->out, "output folder")->required();
    cmd->add_flag("--quiet", a->quiet, "print nothing on success");
    cmd->callback([&run, a, off] {
        a->offset_given = off->count() > 0;
        run = [a] { return run_compare(*a); };
    });
}

}  // namespace rosemotion::app
