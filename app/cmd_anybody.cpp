// `rosemotion anybody ...`: working with AnyBody interpolation files and the
// AnyBody Modeling System. The group holds `cut` (docs/pipeline.md 5,
// frame range); `run` and `results` are added beside it.
#include "commands.hpp"

#include "rosemotion/anyscript.hpp"

#include <cstdio>
#include <memory>

namespace rosemotion::app {

namespace {

struct CutArgs {
    std::string dir, range;
};

int run_cut(const CutArgs& a) {
    int first = 0, last = 0;
    if (!parse_range(a.range, first, last)) {
        std::fprintf(stderr, "rosemotion anybody cut: --range %s: expected A:B with 1 <= A <= B\n", a.range.c_str());
        return 2;
    }
    CutResult r = cut_interpolation_dir(a.dir, first, last);
    std::printf("%s: kept frames %d..%d of %d in %zu files (TimeSerie re-spaced 0..1, %d decimals)\n", a.dir.c_str(),
                first > 0 ? first : 1, last > 0 ? last : r.frames_before, r.frames_before, r.files.size(),
                r.time_decimals);
    return 0;
}

}  // namespace

CLI::App* add_anybody_command(CLI::App& app, CommandRunner& run) {
    auto* group = app.add_subcommand("anybody", "AnyBody interpolation files and the AnyBody Modeling System");
    group->require_subcommand(1);

    auto* cut = group->add_subcommand(
        "cut", "Keep frames A..B of every vector of the interpolation files in DIR (in place, all files or none)");
    auto a = std::make_shared<CutArgs>();
    cut->add_option("DIR", a->dir, "folder of interpolation files (Finger1.any .. TimeSeries.any)")->required();
    cut->add_option("--range", a->range, "frames to keep, A:B (1-based, inclusive; either side may be empty)")
        ->required();
    cut->callback([&run, a] { run = [a] { return run_cut(*a); }; });
    return group;
}

}  // namespace rosemotion::app
