// `rosemotion anybody ...`: working with AnyBody interpolation files and the
// AnyBody Modeling System: `cut` (docs/anyscript.md 8, frame range), `run`
// (docs/anyscript.md 9: files, nStep, macro, AnyBodyCon as a child process) and
// `results` (console logs, output files, .anydata.h5).
#include "anybody/interpolation_files.hpp"
#include "commands.hpp"

#include "anybody/anybody_results.hpp"
#include "anybody/anybody_run.hpp"
#include "formats/anyscript/anyscript_cut.hpp"
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/anyscript/anyscript_writer.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"
#include "util/process.hpp"

#include <unistd.h>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace fs = std::filesystem;

namespace rosemotion::app {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
void on_stop_signal(int sig) { g_stop_signal = sig; }

struct CutArgs {
    std::string dir, range;
};

int run_cut(const CutArgs& a) {
    int first = 0, last = 0;
    if (!parse_range(a.range, first, last)) {
        print_error("--range %s: expected A:B with 1 <= A <= B", a.range.c_str());
        return 2;
    }
    CutResult r = cut_interpolation_dir(a.dir, first, last);
    std::printf("%s: kept frames %d..%d of %d in %zu files (TimeSerie re-spaced 0..1, %d decimals)\n", a.dir.c_str(),
                first > 0 ? first : 1, last > 0 ? last : r.frames_before, r.frames_before, r.files.size(),
                r.time_decimals);
    return 0;
}

// ---- run ---------------------------------------------------------------------------

struct RunArgs {
    std::string main, from, files, ops, nstep, range, output, anybodycon, study = "Main.Study";
    std::string reference = "anybody-horizontal", hand = "right";
    double fps = 0, timeout = 3600;
    bool dry_run = false, reference_given = false;
    std::string arm_estimate = "none";
};

// The file name relative to `base` when it lies inside it, else absolute.
std::string relative_or_absolute(const fs::path& p, const fs::path& base) {
    fs::path abs = fs::absolute(p).lexically_normal();
    fs::path rel = abs.lexically_relative(fs::absolute(base).lexically_normal());
    if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
    return abs.generic_string();
}

// The interpolation files of --files DIR (every *.any but hidden ones), cut to
// --range in a scratch copy when asked.
std::vector<NamedText> files_from_dir(const std::string& dir, const std::string& range, int first, int last,
                                      const std::string& scratch) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError(dir, "not a folder (--files wants a folder of interpolation files)");
    std::vector<NamedText> files;
    for (const auto& e : fs::directory_iterator(dir)) {
        std::string name = e.path().filename().string();
        if (!e.is_regular_file() || name.empty() || name[0] == '.' || e.path().extension() != ".any") continue;
        files.push_back({name, read_file(e.path().string())});
    }
    if (files.empty()) throw InputError(dir, "no .any files in this folder");
    if (range.empty()) return files;
    fs::remove_all(scratch, ec);
    fs::create_directories(scratch);
    write_files_together(scratch, files);
    cut_interpolation_dir(scratch, first, last);
    for (auto& f : files) f.text = read_file((fs::path(scratch) / f.name).string());
    fs::remove_all(scratch, ec);
    return files;
}

// Frames in a set of interpolation files: the length of TimeSerie.
int frames_of(const std::vector<NamedText>& files) {
    for (const auto& f : files) {
        if (f.name != "TimeSeries.any") continue;
        AnyScriptModel m = parse_anyscript(f.text, f.name);
        if (const AnyItem* t = m.find("TimeSerie")) return static_cast<int>(t->value.numbers.size());
    }
    return 0;
}

// The checked numbers of `run`'s options.
struct RunPlan {
    std::vector<AnyBodyOp> ops;
    int first = 0, last = 0;
    long nstep = -1;  // -1: leave alone; 0: the number of frames
    fs::path main_path, model_dir, interpol_dir;
    std::string stem;
};

// Options to a plan; false (after the message) for a usage error (exit 2).
bool plan_run(const RunArgs& a, RunPlan& p) {
    std::error_code ec;
    if (!fs::is_regular_file(a.main, ec)) throw InputError(a.main, "no such AnyScript main file");
    if (!a.from.empty() && !a.files.empty()) {
        print_error("give --from IN or --files DIR, not both");
        return false;
    }
    try {
        p.ops = a.ops.empty() ? default_anybody_ops() : parse_anybody_ops(a.ops);
    } catch (const std::invalid_argument& e) {
        print_error("--ops: %s", e.what());
        return false;
    }
    if (!a.range.empty() && !parse_range(a.range, p.first, p.last)) {
        print_error("--range %s: expected A:B with 1 <= A <= B", a.range.c_str());
        return false;
    }
    if (!a.nstep.empty()) {
        if (a.nstep == "frames") {
            p.nstep = 0;
        } else {
            char* end = nullptr;
            p.nstep = std::strtol(a.nstep.c_str(), &end, 10);
            if (!end || *end || p.nstep < 1) {
                print_error("--nstep %s: expected a whole number >= 1 or \"frames\"", a.nstep.c_str());
                return false;
            }
        }
    }
    if (a.from.empty() && a.files.empty() && !a.range.empty()) {
        print_error("--range needs --from IN or --files DIR");
        return false;
    }
    p.main_path = fs::absolute(a.main).lexically_normal();
    p.model_dir = p.main_path.parent_path();
    p.stem = p.main_path.filename().string().substr(0, p.main_path.filename().string().find('.'));
    p.interpol_dir = p.model_dir / "Model" / "InterpolVec";
    return true;
}

// Step 1: the interpolation files (from --from or --files, else those already
// in the model). Returns their frame count, or -1 (after the message) when
// there are none (exit 2).
int place_interpolation_files(const RunArgs& a, const RunPlan& p) {
    std::vector<NamedText> files;
    std::string files_said;
    if (!a.from.empty()) {
        auto mode = parse_reference_mode(a.reference);
        InterpolationRequest q =
            interpolation_request(a.from, *mode, a.reference_given, a.hand, a.fps, p.first, p.last, a.range);
        q.arm = a.arm_estimate == "identity" ? ArmEstimate::Identity : ArmEstimate::NotMeasured;
        q.on_note = [](const std::string& n) { std::fprintf(stderr, "%s\n", n.c_str()); };
        InterpolationSet set = make_interpolation_files(q);
        files = std::move(set.files);
        files_said = a.from + ": " + set.summary + ", " + set.reference + " reference";
    } else if (!a.files.empty()) {
        // A dry run cuts in the system's temporary folder: the model's stays as it is.
        const fs::path scratch = a.dry_run
                                     ? fs::temp_directory_path() / ("rosemotion-cut-" + std::to_string(::getpid()))
                                     : p.interpol_dir.parent_path() / ".rosemotion-cut";
        files = files_from_dir(a.files, a.range, p.first, p.last, scratch.string());
        files_said =
            a.files + ": " + std::to_string(files.size()) + " files" + (a.range.empty() ? "" : ", frames " + a.range);
    }
    const std::string dir = p.interpol_dir.string();
    if (!files.empty()) {
        // A dry run writes nothing (docs/anyscript.md 9): every step says what it would write.
        if (!a.dry_run) {
            CreatedDirectories made(dir);  // removed again when the write fails
            write_files_together(dir, files);
            made.keep();
        }
        const int frames = frames_of(files);
        std::printf("%s%s -> %s/ (%zu files, %d frames)\n", a.dry_run ? "dry run: would write " : "",
                    files_said.c_str(), dir.c_str(), files.size(), frames);
        return frames;
    }
    std::vector<NamedText> existing;
    std::error_code ec;
    if (fs::is_directory(p.interpol_dir, ec))
        for (const auto& e : fs::directory_iterator(p.interpol_dir))
            if (e.is_regular_file() && e.path().extension() == ".any")
                existing.push_back({e.path().filename().string(), read_file(e.path().string())});
    if (existing.empty()) {
        print_error(
            "%s has no interpolation files yet: give --from IN (a recording, take or BVH) or "
            "--files DIR",
            dir.c_str());
        return -1;
    }
    const int frames = frames_of(existing);
    std::printf("using the interpolation files already in %s/ (%d frames)\n", dir.c_str(), frames);
    return frames;
}

// Step 2: nStep in the main file (--nstep).
void set_nstep(const RunArgs& a, const RunPlan& p, int frames) {
    if (p.nstep < 0) return;
    long n = p.nstep == 0 ? frames : p.nstep;
    if (n < 1) throw InputError(p.interpol_dir.string(), "--nstep frames: no TimeSerie to count the frames of");
    std::string text = read_file(p.main_path.string());
    NStepRewrite rw = rewrite_nstep(text, n);
    if (rw.count == 0)
        throw InputError(p.main_path.string(), "no `nStep = <number>;` to set (--nstep " + a.nstep + ")");
    if (rw.text != text && !a.dry_run) write_file_atomic(p.main_path.string(), rw.text);
    std::string where;
    for (int l : rw.lines) where += (where.empty() ? "" : ", ") + std::to_string(l);
    std::printf("%s%s: nStep = %ld (line %s)\n", a.dry_run ? "dry run: would set " : "", p.main_path.string().c_str(),
                n, where.c_str());
}

// The files step 3 writes and the rest reads.
struct RunFiles {
    fs::path macro, replay_macro, log, out_h5;
    bool save = false, replay = false;
};

// Step 3: the macro (and the replay macro).
RunFiles write_macros(const RunArgs& a, const RunPlan& p) {
    RunFiles f;
    MacroOptions mo;
    mo.main_file = relative_or_absolute(p.main_path, p.model_dir);
    mo.study = a.study;
    f.out_h5 = a.output.empty() ? p.model_dir / "Output" / (p.stem + ".anydata.h5") : fs::absolute(a.output);
    mo.output_h5 = relative_or_absolute(f.out_h5, p.model_dir);
    mo.ops = p.ops;
    f.save = std::find(p.ops.begin(), p.ops.end(), AnyBodyOp::SaveH5) != p.ops.end();
    f.replay = std::find(p.ops.begin(), p.ops.end(), AnyBodyOp::Replay) != p.ops.end();
    if (f.save && !a.dry_run) fs::create_directories(f.out_h5.parent_path());
    f.macro = p.model_dir / (p.stem + ".rosemotion.anymcr");
    f.replay_macro = p.model_dir / (p.stem + ".rosemotion-replay.anymcr");
    f.log = p.model_dir / (p.stem + ".rosemotion.log");
    const char* would = a.dry_run ? "dry run: would write " : "";
    if (!a.dry_run) write_file_atomic(f.macro.string(), format_run_macro(mo));
    std::printf("%smacro: %s\n", would, f.macro.string().c_str());
    if (f.replay) {
        if (!a.dry_run) write_file_atomic(f.replay_macro.string(), format_replay_macro(mo));
        std::printf("%sreplay macro: %s\n", would, f.replay_macro.string().c_str());
    }
    return f;
}

// Step 4: AnyBodyCon as a child process, its output echoed, logged and
// captured; Ctrl-C / SIGTERM go to our own handler (this command only),
// which forwards the stop to the runner.
ProcessResult run_anybodycon_logged(const AnyBodyCon& con, const RunArgs& a, const RunPlan& p, const RunFiles& f,
                                    std::string& captured) {
    std::ofstream log(f.log, std::ios::binary | std::ios::trunc);
    if (!log) throw std::runtime_error(f.log.string() + ": cannot write the log");
    ProcessOptions po = anybodycon_process(con, f.macro.filename().string(), p.model_dir.string(), a.timeout);
    po.on_output = [&](OutputStream, std::string_view piece) {  // the runner's reader thread
        std::fwrite(piece.data(), 1, piece.size(), stdout);
        std::fflush(stdout);
        log.write(piece.data(), static_cast<std::streamsize>(piece.size()));
        log.flush();
        captured.append(piece);
    };
    po.on_line = [](const OutputLine&) {};  // the raw pieces above are all we keep
    g_stop_signal = 0;
    struct sigaction sa {
    }, old_int{}, old_term{};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int);
    ::sigaction(SIGTERM, &sa, &old_term);
    Process child;
    child.start(std::move(po));
    while (child.running() && !child.wait_for(0.05))
        if (g_stop_signal) child.cancel();
    ProcessResult cr = child.result().started ? child.wait() : child.result();
    ::sigaction(SIGINT, &old_int, nullptr);
    ::sigaction(SIGTERM, &old_term, nullptr);
    return cr;
}

// How the run ended, for the user: 0 when AnyBodyCon finished without errors,
// else the exit status after the message.
int judge_run(const ProcessResult& cr, const std::string& captured, const RunArgs& a, const RunFiles& f) {
    const std::string log = f.log.string();
    if (!cr.started) {
        print_error("%s", cr.start_error.c_str());
        return 1;
    }
    std::printf("\nlog: %s\n", log.c_str());
    if (cr.timed_out) {
        print_error("AnyBodyCon did not finish within %g s and was stopped (log: %s)", a.timeout, log.c_str());
        return 1;
    }
    if (cr.cancelled) {
        print_error("interrupted; AnyBodyCon was stopped (log: %s)", log.c_str());
        return 130;
    }
    ConsoleLog parsed = parse_anybodycon_log(captured, log);
    if (cr.signal) {
        print_error("AnyBodyCon was killed by signal %d (log: %s)", cr.signal, log.c_str());
        return 1;
    }
    if (cr.exit_code != 0 || !parsed.errors.empty()) {
        if (cr.exit_code != 0)
            print_error("AnyBodyCon failed: %s, %zu error(s) in the log (log: %s)",
                        describe_anybodycon_exit(cr.exit_code).c_str(), parsed.errors.size(), log.c_str());
        else
            print_error("AnyBodyCon reported %zu error(s) (log: %s)", parsed.errors.size(), log.c_str());
        for (std::size_t i = 0; i < parsed.errors.size() && i < 5; ++i)
            std::fprintf(stderr, "  %s\n", parsed.errors[i].c_str());
        return 1;
    }
    std::printf("AnyBodyCon finished in %.1f s: %zu commands, %zu values dumped, %zu warnings\n", cr.seconds,
                parsed.commands.size(), parsed.values.size(), parsed.warnings.size());
    for (const auto& v : parsed.values) std::printf("  %s\n", v.name.c_str());
    return 0;
}

// After a good run: the study output's index and the replay in the GUI.
int after_run(const AnyBodyCon& con, const RunPlan& p, const RunFiles& f) {
    std::error_code ec;
    if (f.save) {
        if (!fs::is_regular_file(f.out_h5, ec)) {
            print_error("AnyBodyCon finished but did not write %s (log: %s)", f.out_h5.string().c_str(),
                        f.log.string().c_str());
            return 1;
        }
        H5Results h5 = read_anydata_h5_index(f.out_h5.string());
        std::size_t n = 0;
        for (const auto& e : h5.entries) n += e.dataset;
        std::printf("study output: %s (%zu series; list them with: rosemotion anybody results %s)\n",
                    f.out_h5.string().c_str(), n, shell_quote_for_display({f.out_h5.string()}).c_str());
    }
    if (!f.replay) return 0;
    fs::path gui_dir = fs::path(con.path).parent_path();
    std::string gui;
    for (const char* name : {"AnyBody.exe", "AnyBody"})
        if (fs::exists(gui_dir / name, ec)) gui = (gui_dir / name).string();
    if (gui.empty()) {
        std::printf("replay: no AnyBody GUI beside %s; open %s in AnyBody to replay\n", con.path.c_str(),
                    f.replay_macro.string().c_str());
        return 0;
    }
    std::vector<std::string> gargv = con.launcher;
    gargv.insert(gargv.end(), {gui, "-m", f.replay_macro.filename().string()});
    std::string err = spawn_detached(gargv, p.model_dir.string());
    if (err.empty())
        std::printf("replay: opened %s\n", shell_quote_for_display(gargv).c_str());
    else
        print_error("replay: cannot start the AnyBody GUI: %s", err.c_str());
    return 0;
}

int run_run(const RunArgs& a) {
    RunPlan p;
    if (!plan_run(a, p)) return 2;
    const int frames = place_interpolation_files(a, p);  // 1.
    if (frames < 0) return 2;
    set_nstep(a, p, frames);                // 2.
    const RunFiles f = write_macros(a, p);  // 3.

    // 4. AnyBodyCon.
    std::vector<std::string> searched;
    std::optional<AnyBodyCon> con;
    try {
        con = find_anybodycon(a.anybodycon, &searched);
    } catch (const std::runtime_error& e) {
        print_error("%s\nThe macro is ready: %s", e.what(), f.macro.string().c_str());
        return 2;
    }
    std::vector<std::string> argv =
        con ? anybodycon_argv(*con, f.macro.filename().string())
            : anybodycon_argv(AnyBodyCon{"AnyBodyCon.exe", {}, ""}, f.macro.filename().string());
    if (a.dry_run) {
        std::printf("dry run: would run in %s:\n  %s\n", p.model_dir.string().c_str(),
                    shell_quote_for_display(argv).c_str());
        if (!con) std::printf("(no AnyBodyCon configured or found: give --anybodycon PATH)\n");
        return 0;
    }
    if (!con) {
        std::string where;
        for (const auto& s2 : searched) where += "\n  " + s2;
        print_error(
            "no AnyBodyCon configured or found; looked at:%s\nEverything else is ready: run the "
            "macro %s with AnyBodyCon (-m) in %s, or give --anybodycon PATH.",
            where.c_str(), f.macro.string().c_str(), p.model_dir.string().c_str());
        return 2;
    }
    std::printf("running (%s, time limit %s): %s\n", con->found_by.c_str(),
                a.timeout > 0 ? (std::to_string(static_cast<long>(a.timeout)) + " s").c_str() : "none",
                shell_quote_for_display(argv).c_str());
    std::fflush(stdout);
    std::string captured;
    const ProcessResult cr = run_anybodycon_logged(*con, a, p, f, captured);
    if (int rc = judge_run(cr, captured, a, f); rc != 0) return rc;
    return after_run(*con, p, f);  // 5.
}

// ---- results ------------------------------------------------------------------------

struct ResultsArgs {
    std::string file, csv;
    std::vector<std::string> series;
    bool list = false;
};

std::string shape_text(const std::vector<std::size_t>& shape) {
    if (shape.empty()) return "scalar";
    std::string s;
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? "x" : "") + std::to_string(shape[i]);
    return s;
}

int run_results(const ResultsArgs& a) {
    ResultsFile r = open_results(a.file);
    if (a.series.empty()) {
        auto items = r.list();
        std::size_t numeric = 0;
        for (const auto& it : items) numeric += !it.shape.empty() || it.type == "number";
        std::printf("%s: %s", a.file.c_str(), to_string(r.kind));
        if (r.h5) std::printf(", %s", r.h5->study_output.c_str());
        if (r.output) std::printf(", study %s, %zu rows", r.output->study.c_str(), r.output->rows);
        if (r.log && !r.log->version.empty()) std::printf(", AnyBodyCon %s", r.log->version.c_str());
        std::printf(", %zu entries\n", items.size());
        if (r.log)
            std::printf("%zu macro commands, %zu errors, %zu warnings\n", r.log->commands.size(), r.log->errors.size(),
                        r.log->warnings.size());
        std::size_t width = 0;
        for (const auto& it : items) width = std::max(width, it.path.size());
        for (const auto& it : items)
            std::printf("%-*s  %-16s %-10s %s\n", static_cast<int>(width), it.path.c_str(), it.type.c_str(),
                        (it.shape.empty() && it.type != "number" ? "" : shape_text(it.shape)).c_str(), it.note.c_str());
        if (r.log)
            for (const auto& e : r.log->errors) std::printf("error: %s\n", e.c_str());
        return 0;
    }
    std::vector<Series> series;
    for (const auto& p : a.series) series.push_back(r.series(p));
    std::optional<Series> t = r.time();
    std::string csv = format_series_csv(series, t ? &*t : nullptr);
    if (a.csv.empty() || a.csv == "-") {
        std::fwrite(csv.data(), 1, csv.size(), stdout);
    } else {
        write_file_atomic(a.csv, csv);
        std::size_t cols = 0, rows = 0;
        for (const auto& s2 : series) cols += s2.columns(), rows = std::max(rows, s2.rows());
        std::printf("%s: %zu series (%zu columns, %zu rows%s) -> %s\n", a.file.c_str(), series.size(), cols, rows,
                    t && t->rows() == rows ? ", with time t" : "", a.csv.c_str());
    }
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

    auto* rc = group->add_subcommand(
        "run",
        "Put interpolation files into <folder of MAIN>/Model/InterpolVec/, set nStep, write the macro and run "
        "AnyBodyCon on it (docs/anyscript.md 9)");
    auto r = std::make_shared<RunArgs>();
    rc->add_option("--main", r->main, "the model's main AnyScript file (e.g. HAND.Main.any)")->required();
    rc->add_option("--from", r->from, "make the interpolation files from this recording, take or hand BVH");
    rc->add_option("--files", r->files, "or copy these interpolation files (a folder, e.g. from convert --to anybody)");
    rc->add_option("--ops", r->ops,
                   "operations, comma-separated: load,initial-conditions,kinematics,inverse-dynamics,"
                   "dump,save-h5,replay (default: all but replay, which opens the AnyBody GUI)");
    rc->add_option("--nstep", r->nstep,
                   "rewrite every `nStep = ...;` of MAIN to N time steps (or \"frames\": the "
                   "number of frames)");
    rc->add_option("--range", r->range, "keep frames A..B (1-based, inclusive) of the input or of --files");
    rc->add_option("--output", r->output,
                   "where the study output is saved (default <folder of MAIN>/Output/"
                   "<name>.anydata.h5)");
    rc->add_option("--anybodycon", r->anybodycon,
                   "AnyBodyCon program (or its folder; a .exe runs through wine); "
                   "default: $ROSEMOTION_ANYBODYCON, PATH, Wine prefixes");
    rc->add_option("--timeout", r->timeout, "stop AnyBodyCon after S seconds (0: no limit)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    rc->add_option("--study", r->study, "the AnyBodyStudy the operations run on")->capture_default_str();
    auto* ref = rc->add_option("--reference", r->reference, "reference pose for the angles, with --from")
                    ->check(CLI::IsMember({"first-frame", "anybody-horizontal", "anybody-vertical"}))
                    ->capture_default_str();
    rc->add_option("--fps", r->fps, "frame-rate limit, with --from")->check(CLI::PositiveNumber);
    rc->add_option("--arm-estimate", r->arm_estimate,
                   "with --from, without arm data: none (Wrist/Elbow files hold the neutral posture) or identity "
                   "(the original program's estimate)")
        ->check(CLI::IsMember({"none", "identity"}))
        ->capture_default_str();
    rc->add_option("--hand", r->hand, "which hand to solve, with --from")
        ->check(CLI::IsMember({"right", "left"}))
        ->capture_default_str();
    rc->add_flag("--dry-run", r->dry_run, "print what would be written and run, write and run nothing");
    rc->callback([&run, r, ref] {
        r->reference_given = ref->count() > 0;
        run = [r] { return run_run(*r); };
    });

    auto* res = group->add_subcommand(
        "results",
        "List or extract what AnyBody gave back: an AnyBodyCon console log, an AnyBody output file or a "
        "saved study output (.anydata.h5)");
    auto q = std::make_shared<ResultsArgs>();
    res->add_option("FILE", q->file, "console log, output file (AnyOutputFile) or .anydata.h5")->required();
    auto* list = res->add_flag("--list", q->list, "list every value or series with its type and shape (the default)");
    auto* ser = res->add_option("--series", q->series,
                                "model paths of the series to extract (Main.Study.Output.X, "
                                "Output.X or X; references are followed)");
    res->add_option("--csv", q->csv, "write the extracted series to this CSV (default: standard output)")->needs(ser);
    list->excludes(ser);
    res->callback([&run, q] { run = [q] { return run_results(*q); }; });
    return group;
}

}  // namespace rosemotion::app
