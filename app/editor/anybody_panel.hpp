// The AnyBody panel (issue 12): runs the AnyBody Modeling System on the
// current clip's in/out range and shows what it gives back on the timeline.
//
// Run does what `rosemotion anybody run --from EDIT` does (docs/anyscript.md
// 9), with the same code: the interpolation files of the in/out range
// (app/cli/interpolation.hpp, the solve of `convert` of the saved edit) into
// <folder of the main file>/Model/InterpolVec/, nStep in the main file
// ("frames": the frames sent), the macro <stem>.rosemotion.anymcr, and
// AnyBodyCon (found as the CLI finds it, or the panel's path) as a child
// process (util/process.hpp) whose log streams into the panel; Cancel stops
// it and its children; the time limit applies. Without AnyBodyCon the files
// and the macro are written and the panel shows the command to run elsewhere.
//
// Results: the saved study output (.anydata.h5) or, without one, the console
// log; its series are listed, the chosen ones drawn on the timeline: step k
// of the study is accepted frame k of the range sent (when nStep differs
// from the frames, steps are spread evenly over them), and saved as CSV
// (anybody_results.hpp format_series_csv, as `anybody results --csv`).
//
// Threads: everything on the UI thread but the log lines, which the
// process's reader thread appends under a mutex.
#pragma once

#include "editor/editor_app.hpp"

#include "anybody/anybody_results.hpp"
#include "anybody/anybody_run.hpp"
#include "solve/angles.hpp"
#include "util/process.hpp"

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace rosemotion::editor {

class AngleModel;

struct AnyBodyForm {
    std::string main;  ///< the model's main .any file (kept in the settings)
    std::string con;   ///< AnyBodyCon (kept in the settings); empty: $ROSEMOTION_ANYBODYCON, PATH, Wine prefixes
    std::string ops = "load,initial-conditions,kinematics,inverse-dynamics,dump,save-h5";
    std::string nstep = "frames";  ///< "frames", a whole number, or "" (leave the main file's)
    double timeout_s = 3600;       ///< 0: no limit
    std::string study = "Main.Study";
    ReferenceMode reference = ReferenceMode::AnyBodyHorizontal;  ///< as `anybody run`'s default
    HandType hand = HandType::Right;
    ArmEstimate arm = ArmEstimate::NotMeasured;
};

/// The clip the run sends: what EditorApp knows of its in/out range.
struct AnyBodyClip {
    std::shared_ptr<const AngleModel> model;
    std::vector<int> clip_frames;       ///< the whole clip, source frames in clip order
    int list_in = 0, list_out = -1;     ///< the in/out positions in it
    std::vector<double> position_time;  ///< timeline seconds of each clip position
    std::string source;                 ///< the file's path (the header's source)
};

enum class AnyBodyState { Idle, Running, Finished, Failed, NoAnyBodyCon };

class AnyBodyPanel {
public:
    AnyBodyPanel() = default;
    ~AnyBodyPanel();
    AnyBodyForm form;

    /// Writes the files and the macro and starts AnyBodyCon (false, with
    /// message(), when something is wrong: no main file, no frames, a write
    /// error; or when AnyBodyCon is not found: then state() NoAnyBodyCon
    /// and command() says what to run elsewhere).
    bool run(const AnyBodyClip& clip);
    void cancel();
    /// Once per UI frame: takes a finished run's result and reads the results back.
    void update();
    /// Waits for a running AnyBodyCon (tests), then update().
    void wait();
    AnyBodyState state() const { return state_; }
    bool running() const { return state_ == AnyBodyState::Running; }
    const std::string& message() const { return message_; }
    /// The command line to run AnyBodyCon (shell-quoted), in `model_dir()`.
    const std::string& command() const { return command_; }
    std::vector<std::string> log_lines() const;
    /// ERROR lines of the log (and "Model loading skipped").
    const std::vector<std::string>& errors() const { return errors_; }
    const ProcessResult& process_result() const { return result_; }
    /// The files of the last run.
    std::string macro_path, log_path, h5_path, model_dir;
    int frames_sent = 0;
    /// The timeline time of each frame sent (accepted frames of the in/out range).
    const std::vector<double>& sent_times() const { return sent_t_; }

    /// The results read back (nullopt before a good run or a load_results()).
    const std::optional<ResultsFile>& results() const { return results_; }
    /// Reads a results file (h5, output file or log) as the run's; errors in message().
    bool load_results(const std::string& path);
    /// Numeric series of the results (path, shape), as listed.
    const std::vector<ResultsFile::Item>& series_items() const { return items_; }
    /// Shows (or hides) a series on the timeline.
    bool show_series(const std::string& path, bool on = true);
    const std::vector<Series>& shown() const { return shown_; }
    /// Timeline seconds of step k of a series with `rows` steps.
    double step_time(std::size_t k, std::size_t rows) const;
    /// Writes the shown series as CSV (step, t, columns); false with message().
    bool export_csv(const std::string& path);

    /// Draws the panel's content into the current ImGui window (the side panel).
    void draw(const std::function<AnyBodyClip()>& clip);
    /// Draws the shown series into `r` on the timeline's time axis.
    void draw_plot(const LayoutRects::Rect& r, const TimelineGeometry& g);
    bool has_plot() const { return !shown_.empty(); }
    /// The plot's value range in the last frame, and where it was drawn.
    double y_min() const { return y0_; }
    double y_max() const { return y1_; }
    LayoutRects::Rect plot() const { return plot_; }

private:
    bool write_inputs(const AnyBodyClip& clip, std::vector<std::string>& argv);
    void finish_run();
    void list_series();

    AnyBodyState state_ = AnyBodyState::Idle;
    std::string message_, command_;
    std::unique_ptr<Process> process_;
    std::optional<AnyBodyCon> con_;
    mutable std::mutex log_mutex_;
    std::vector<std::string> log_;
    std::string captured_;
    std::vector<std::string> errors_;
    ProcessResult result_;
    std::vector<double> sent_t_;
    std::optional<ResultsFile> results_;
    std::vector<ResultsFile::Item> items_;
    std::vector<Series> shown_;
    double y0_ = 0, y1_ = 1;
    LayoutRects::Rect plot_;
    char main_buf_[1024] = "", con_buf_[1024] = "", ops_buf_[256] = "", nstep_buf_[32] = "", csv_buf_[1024] = "";
    int selected_ = -1;
};

}  // namespace rosemotion::editor
