// `rosemotion report` and `rosemotion bench report` (docs/report.md 1): the
// command-line face of report/take_report.hpp.
#include "commands.hpp"

#include "report/take_report.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

extern char** environ;

namespace rosemotion::app {

namespace {

struct ReportArgs {
    std::string input, out, range, hand, anybody, compare, joint = "RightHandIndex3", axis = "x";
    std::vector<int> snapshots;
    std::vector<std::string> anybody_series;
    double offset_s = 0;
    bool offset_given = false, quiet = false;
};

// Arguments into engine options; nonzero: the exit code of a usage error.
int report_options(const ReportArgs& a, report::ReportOptions& o) {
    o.input = a.input;
    if (!a.range.empty() && !parse_range(a.range, o.first, o.last)) {
        print_error("--range %s: expected A:B with 1 <= A <= B (frames, 1-based)", a.range.c_str());
        return 2;
    }
    o.snapshots = a.snapshots;
    if (!a.hand.empty()) o.hand = a.hand == "left" ? HandType::Left : HandType::Right;
    o.anybody = a.anybody;
    o.anybody_series = a.anybody_series;
    if (!a.anybody_series.empty() && a.anybody.empty()) {
        print_error("--anybody-series needs --anybody RESULTS");
        return 2;
    }
    o.compare_ref = a.compare;
    o.compare_joint = a.joint;
    o.compare_axis = a.axis == "x" ? 0 : a.axis == "y" ? 1 : 2;
    if (a.offset_given) o.compare_offset_s = a.offset_s;
    return 0;
}

int run_report(const ReportArgs& a) {
    report::ReportOptions o;
    if (int rc = report_options(a, o)) return rc;
    std::error_code ec;
    if (std::filesystem::is_directory(a.out, ec)) {
        print_error("--out %s is a folder (report writes one .html file)", a.out.c_str());
        return 2;
    }
    const report::Report r = report::build_report(o);
    write_file_atomic(a.out, r.html);
    if (!a.quiet)
        std::printf("%s: report of %d frames (%d accepted), %d embedded images -> %s (%zu bytes)\n", a.input.c_str(),
                    r.frames, r.accepted, r.images, a.out.c_str(), r.html.size());
    return 0;
}

// ---- bench report ------------------------------------------------------------------------------

struct BenchReportArgs {
    std::string take = "/tmp/ten120.take";
    int runs = 3;
};

double wall_of(const std::vector<std::string>& argv) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    std::vector<char*> args;
    for (auto& s : argv) args.push_back(const_cast<char*>(s.c_str()));
    args.push_back(nullptr);
    pid_t pid;
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1;
    int status = 0;
    waitpid(pid, &status, 0);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? t : -1;
}

int run_bench_report(const BenchReportArgs& a) {
    if (!std::filesystem::exists(a.take)) {
        print_error(
            "%s: no such take; make one with: rosemotion record --source synthetic:mix --rate 120 "
            "--as-fast-as-possible --duration 600 --hand right --out %s",
            a.take.c_str(), a.take.c_str());
        return 2;
    }
    char exe[4096];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    const std::string self = n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : "rosemotion";
    const std::string out = "/tmp/rosemotion-bench-report-" + std::to_string(getpid()) + ".html";
    std::vector<double> walls;
    for (int i = 0; i < a.runs; ++i) {
        const double w = wall_of({self, "report", a.take, "--out", out, "--quiet"});
        if (w < 0) {
            print_error("`rosemotion report %s` failed", a.take.c_str());
            return 1;
        }
        walls.push_back(w);
    }
    std::sort(walls.begin(), walls.end());
    report::ReportOptions o;
    o.input = a.take;
    const report::Report r = report::build_report(o);  // the stages, in this process
    const auto size = std::filesystem::file_size(out);
    std::filesystem::remove(out);
    std::printf("bench report: %s, %d frames (%d accepted), %d embedded images, %.1f MB of HTML\n", a.take.c_str(),
                r.frames, r.accepted, r.images, size / 1e6);
    std::printf("  whole `rosemotion report` (%d runs): median %.2f s, best %.2f s   [target <= 5 s: %s]\n", a.runs,
                walls[walls.size() / 2], walls.front(), walls[walls.size() / 2] <= 5 ? "met" : "NOT met");
    const auto& t = r.timing;
    std::printf(
        "  stages (one in-process run): load %.2f s, solve %.2f s, render %.2f s, plots and tables %.2f s, "
        "page %.2f s\n",
        t.load_s, t.solve_s, t.render_s, t.plots_s, t.html_s);
    return 0;
}

}  // namespace

void add_report_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand("report",
                                   "One self-contained, printable HTML report of a take: facts, tracking quality, "
                                   "contact sheet, snapshots, joint-angle plots, range of motion");
    auto a = std::make_shared<ReportArgs>();
    cmd->add_option("IN", a->input, "take, Leap recording (.json, .json.lz, JSON lines) or edit (.rmedit)")->required();
    cmd->add_option("--out", a->out, "the HTML file to write")->required();
    cmd->add_option("--range", a->range, "A:B: frames A..B of the input (1-based, inclusive)");
    cmd->add_option("--snapshot", a->snapshots,
                    "frames N... to draw (1-based; default: start, middle, end and the frames of largest flexion)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--hand", a->hand, "hand to solve (default: right when the take has it)")
        ->check(CLI::IsMember({"right", "left"}));
    cmd->add_option("--anybody", a->anybody, "AnyBody results (console log, output file or .anydata.h5) to plot");
    cmd->add_option("--anybody-series", a->anybody_series,
                    "model paths of the AnyBody series to plot (default: its time series, up to 6)");
    cmd->add_option("--compare", a->compare, "a reference to compare with, as `rosemotion compare` reads it");
    cmd->add_option("--joint", a->joint, "--compare: the joint (as compare --joint)")->capture_default_str();
    cmd->add_option("--axis", a->axis, "--compare: the axis")
        ->check(CLI::IsMember({"x", "y", "z"}))
        ->capture_default_str();
    auto* off = cmd->add_option("--offset", a->offset_s, "--compare: the offset in seconds instead of the search");
    cmd->add_flag("--quiet", a->quiet, "print nothing on success");
    cmd->callback([&run, a, off] {
        a->offset_given = off->count() > 0;
        run = [a] { return run_report(*a); };
    });
}

void add_bench_report_command(CLI::App& bench, CommandRunner& run) {
    auto* cmd =
        bench.add_subcommand("report", "Time `rosemotion report` of a take (goal for a 10-minute take: <= 5 s)");
    auto a = std::make_shared<BenchReportArgs>();
    cmd->add_option("--take", a->take,
                    "the take (make a 10-minute one with: rosemotion record --source synthetic:mix --rate 120 "
                    "--as-fast-as-possible --duration 600 --hand right --out /tmp/ten120.take)")
        ->capture_default_str();
    cmd->add_option("--runs", a->runs, "timed runs")->check(CLI::PositiveNumber)->capture_default_str();
    cmd->callback([&run, a] { run = [a] { return run_bench_report(*a); }; });
}

}  // namespace rosemotion::app
