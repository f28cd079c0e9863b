// The AnyBody panel: files, macro, AnyBodyCon in the background, results
// read back (anybody_panel.hpp). The steps follow `rosemotion anybody run`
// (app/cli/cmd_anybody.cpp) with the same engine calls.
#include "editor/anybody_panel.hpp"

#include "anybody/interpolation_files.hpp"  // the interpolation files of `anybody run --from`
#include "editor/angle_model.hpp"

#include "formats/anyscript/anyscript_writer.hpp"
#include "solve/solver.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace rosemotion::editor {

namespace fs = std::filesystem;

namespace {

std::string relative_or_absolute(const fs::path& p, const fs::path& base) {  // as cmd_anybody.cpp
    fs::path abs = fs::absolute(p).lexically_normal();
    fs::path rel = abs.lexically_relative(fs::absolute(base).lexically_normal());
    if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
    return abs.generic_string();
}

}  // namespace

AnyBodyPanel::~AnyBodyPanel() {
    if (process_) process_->cancel();
    process_.reset();  // waits for the child and its reader thread
}

std::vector<std::string> AnyBodyPanel::log_lines() const {
    std::lock_guard<std::mutex> l(log_mutex_);
    return log_;
}

// Steps 1-3 of `anybody run`: interpolation files, nStep, macro. Fills argv.
bool AnyBodyPanel::write_inputs(const AnyBodyClip& clip, std::vector<std::string>& argv) {
    std::error_code ec;
    if (form.main.empty() || !fs::is_regular_file(form.main, ec))
        throw InputError(form.main.empty() ? std::string("(no main file)") : form.main,
                         "no such AnyScript main file (choose the model's main .any file)");
    if (!clip.model || !clip.model->store()) throw std::runtime_error("AnyBody needs a Leap recording or take");
    const std::vector<AnyBodyOp> ops = parse_anybody_ops(form.ops);  // std::invalid_argument: shown
    const fs::path main_path = fs::absolute(form.main).lexically_normal();
    model_dir = main_path.parent_path().string();
    const std::string stem = main_path.filename().string().substr(0, main_path.filename().string().find('.'));
    const fs::path interpol = main_path.parent_path() / "Model" / "InterpolVec";

    // 1. The files of the range, as convert / anybody run --from of the edit.
    InterpolationRequest q;
    q.in = clip.source;
    q.reference = form.reference;
    q.hand = form.hand;
    q.arm = form.arm;
    q.store = clip.model->store();
    q.source_frames = clip.clip_frames;
    q.list_in = clip.list_in;
    q.list_out = clip.list_out;
    q.cache = clip.model->cache();
    q.on_note = [this](const std::string& note) {  // the reader's and the solve's notes, first in the log
        std::lock_guard<std::mutex> l(log_mutex_);
        log_.push_back(note);
    };
    InterpolationSet set = make_interpolation_files(q);
    {
        CreatedDirectories made(interpol.string());
        write_files_together(interpol.string(), set.files);
        made.keep();
    }
    frames_sent = set.frames;
    // Where each frame sent lies on the timeline (the same solve's accepted frames).
    SolveOptions so;
    so.reference = form.reference;
    so.hand = form.hand;
    so.list_in = clip.list_in;
    so.list_out = clip.list_out;
    const SolveResult r = solve(*clip.model->cache(), clip.clip_frames, so);
    sent_t_.clear();
    std::size_t pos = 0;
    for (int sf : r.track.source_frames) {  // accepted frames in clip order: walk the positions once
        while (pos < clip.clip_frames.size() && clip.clip_frames[pos] != sf) ++pos;
        sent_t_.push_back(pos < clip.position_time.size() ? clip.position_time[pos] : 0);
    }
    // 2. nStep.
    if (!form.nstep.empty()) {
        const long n = form.nstep == "frames" ? set.frames : std::strtol(form.nstep.c_str(), nullptr, 10);
        if (n < 1) throw std::invalid_argument("nStep " + form.nstep + ": expected a whole number >= 1 or \"frames\"");
        const std::string text = read_file(main_path.string());
        NStepRewrite rw = rewrite_nstep(text, n);
        if (rw.count == 0) throw InputError(main_path.string(), "no `nStep = <number>;` to set");
        if (rw.text != text) write_file_atomic(main_path.string(), rw.text);
    }
    // 3. The macro.
    MacroOptions mo;
    mo.main_file = relative_or_absolute(main_path, model_dir);
    mo.study = form.study;
    const fs::path h5 = main_path.parent_path() / "Output" / (stem + ".anydata.h5");
    mo.output_h5 = relative_or_absolute(h5, model_dir);
    mo.ops = ops;
    if (std::find(ops.begin(), ops.end(), AnyBodyOp::SaveH5) != ops.end()) fs::create_directories(h5.parent_path());
    h5_path = h5.string();
    macro_path = (main_path.parent_path() / (stem + ".rosemotion.anymcr")).string();
    log_path = (main_path.parent_path() / (stem + ".rosemotion.log")).string();
    write_file_atomic(macro_path, format_run_macro(mo));
    std::vector<std::string> searched;
    con_ = find_anybodycon(form.con, &searched);  // a bad configured path throws: shown
    const AnyBodyCon shown = con_ ? *con_ : AnyBodyCon{"AnyBodyCon.exe", {}, ""};
    argv = anybodycon_argv(shown, fs::path(macro_path).filename().string());
    command_ = "cd " + shell_quote_for_display({model_dir}) + " && " + shell_quote_for_display(argv);
    return true;
}

bool AnyBodyPanel::run(const AnyBodyClip& clip) {
    if (running()) return false;
    {
        std::lock_guard<std::mutex> l(log_mutex_);
        log_.clear();
        captured_.clear();
    }
    errors_.clear();
    results_.reset();
    items_.clear();
    shown_.clear();
    result_ = {};
    std::vector<std::string> argv;
    try {
        write_inputs(clip, argv);
    } catch (const std::exception& e) {
        state_ = AnyBodyState::Failed;
        message_ = e.what();
        return false;
    }
    if (!con_) {
        state_ = AnyBodyState::NoAnyBodyCon;
        message_ = "No AnyBodyCon here (Linux without Wine, or not installed): the " + std::to_string(frames_sent) +
                   " frames, nStep and the macro are written. Run elsewhere, in the model folder:";
        return false;
    }
    ProcessOptions po = anybodycon_process(*con_, fs::path(macro_path).filename().string(), model_dir, form.timeout_s);
    po.on_output = [this](OutputStream, std::string_view piece) {  // the reader thread
        std::lock_guard<std::mutex> l(log_mutex_);
        captured_.append(piece);
    };
    po.on_line = [this](const OutputLine& line) {
        std::lock_guard<std::mutex> l(log_mutex_);
        log_.push_back(line.text);
    };
    process_ = std::make_unique<Process>();
    if (!process_->start(std::move(po))) {
        state_ = AnyBodyState::Failed;
        message_ = process_->result().start_error;
        process_.reset();
        return false;
    }
    state_ = AnyBodyState::Running;
    message_ = "running " + command_;
    return true;
}

void AnyBodyPanel::cancel() {
    if (process_) process_->cancel();
}

void AnyBodyPanel::wait() {
    if (process_) process_->wait();
    update();
}

void AnyBodyPanel::update() {
    if (state_ != AnyBodyState::Running || !process_ || process_->running()) return;
    result_ = process_->wait();
    process_.reset();
    finish_run();
}

// How the run ended (as judge_run of the CLI), then the results read back.
void AnyBodyPanel::finish_run() {
    std::string captured;
    {
        std::lock_guard<std::mutex> l(log_mutex_);
        captured = captured_;
    }
    try {
        write_file_atomic(log_path, captured);
    } catch (const std::exception&) {}
    state_ = AnyBodyState::Failed;
    if (result_.timed_out) {
        message_ = "AnyBodyCon did not finish within " + std::to_string(static_cast<long>(form.timeout_s)) +
                   " s and was stopped";
        return;
    }
    if (result_.cancelled) {
        message_ = "cancelled; AnyBodyCon and its children were stopped";
        return;
    }
    try {
        errors_ = parse_anybodycon_log(captured, log_path).errors;
    } catch (const std::exception& e) {
        message_ = e.what();
        return;
    }
    if (result_.signal) {
        message_ = "AnyBodyCon was killed by signal " + std::to_string(result_.signal);
        return;
    }
    if (result_.exit_code != 0 || !errors_.empty()) {
        message_ = result_.exit_code != 0 ? "AnyBodyCon failed: " + describe_anybodycon_exit(result_.exit_code) + ", " +
                                                std::to_string(errors_.size()) + " error(s) in the log"
                                          : "AnyBodyCon reported " + std::to_string(errors_.size()) + " error(s)";
        return;
    }
    std::error_code ec;
    const bool h5 = fs::is_regular_file(h5_path, ec);
    if (!load_results(h5 ? h5_path : log_path)) return;
    state_ = AnyBodyState::Finished;
    char buf[160];
    std::snprintf(buf, sizeof buf, "finished in %.1f s: %zu series read back from ", result_.seconds, items_.size());
    message_ = buf + fs::path(h5 ? h5_path : log_path).filename().string();
}

bool AnyBodyPanel::load_results(const std::string& path) {
    try {
        results_ = open_results(path);
    } catch (const std::exception& e) {
        message_ = e.what();
        results_.reset();
        return false;
    }
    list_series();
    return true;
}

void AnyBodyPanel::list_series() {
    items_.clear();
    shown_.clear();
    for (ResultsFile::Item& it : results_->list())
        if (!it.shape.empty() && it.type != "folder") items_.push_back(std::move(it));
}

bool AnyBodyPanel::show_series(const std::string& path, bool on) {
    auto it = std::find_if(shown_.begin(), shown_.end(), [&](const Series& s) { return s.path == path; });
    if (!on) {
        if (it != shown_.end()) shown_.erase(it);
        return true;
    }
    if (it != shown_.end() || !results_) return it != shown_.end();
    try {
        shown_.push_back(results_->series(path));
    } catch (const std::exception& e) {
        message_ = e.what();
        return false;
    }
    return true;
}

// Step k of `rows` steps: frame k of those sent when the counts agree; else
// the steps spread evenly over the frames sent (the study's tStart..tEnd).
double AnyBodyPanel::step_time(std::size_t k, std::size_t rows) const {
    if (sent_t_.empty()) return static_cast<double>(k);
    if (rows == sent_t_.size() || rows < 2) return sent_t_[std::min(k, sent_t_.size() - 1)];
    const double x = static_cast<double>(k) * static_cast<double>(sent_t_.size() - 1) / static_cast<double>(rows - 1);
    const std::size_t a = std::min(static_cast<std::size_t>(x), sent_t_.size() - 1);
    const std::size_t b = std::min(a + 1, sent_t_.size() - 1);
    return sent_t_[a] + (x - static_cast<double>(a)) * (sent_t_[b] - sent_t_[a]);
}

bool AnyBodyPanel::export_csv(const std::string& path) {
    if (shown_.empty() || !results_) {
        message_ = "choose the series to export first";
        return false;
    }
    try {
        std::optional<Series> t = results_->time();
        write_file_atomic(path, format_series_csv(shown_, t ? &*t : nullptr));
    } catch (const std::exception& e) {
        message_ = path + ": " + e.what();
        return false;
    }
    message_ = "saved " + path;
    return true;
}

}  // namespace rosemotion::editor
