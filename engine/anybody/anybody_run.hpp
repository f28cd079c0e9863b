// Driving the AnyBody Modeling System (docs/anyscript.md
// 9): the interpolation files go into <folder of the main file>/Model/
// InterpolVec/, the study's nStep is set in the main file, a macro file says
// what AnyBodyCon does, and AnyBodyCon runs it as a child process.
#pragma once

#include "formats/anyscript/anyscript_cut.hpp"
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/anyscript/anyscript_writer.hpp"
#include "util/process.hpp"

#include <optional>
#include <string>
#include <vector>

namespace rosemotion {

/// The operations of the original workflow, in the order they run.
enum class AnyBodyOp { Load, InitialConditions, Kinematics, InverseDynamics, Dump, SaveH5, Replay };

/// Parses "load,initial-conditions,kinematics,inverse-dynamics,dump,save-h5,replay"
/// (any subset, any order, no repeats); the result is in run order. Throws
/// std::invalid_argument naming an unknown or repeated operation, or
/// operations without `load` (every macro starts by loading the model).
std::vector<AnyBodyOp> parse_anybody_ops(const std::string& list);
const char* to_string(AnyBodyOp op);
/// The default: everything but replay (which opens the GUI).
std::vector<AnyBodyOp> default_anybody_ops();

struct MacroOptions {
    std::string main_file;  ///< as the macro names it (relative to the macro's folder, normally)
    std::string study = "Main.Study";
    std::string output_h5;  ///< as the macro names it ("Save data" --file=...)
    std::vector<AnyBodyOp> ops;
};

/// The run macro: `load "MAIN"`, then per operation `operation STUDY.X` +
/// `run`, the dumps of STUDY.Output.JointAngleOutputs, STUDY.nStep and
/// Main.HumanModel.Mannequin.Posture.Right, `classoperation STUDY.Output
/// "Save data" --type="Deep" --file="OUT"`, and `exit`. One command a line,
/// '\n' line ends (docs/anyscript.md 9.4). Replay is not part of it (see
/// format_replay_macro).
std::string format_run_macro(const MacroOptions& o);
/// The replay macro the GUI opens afterwards: load the model, load the saved
/// study output, STUDY.ReplayKinematics.
std::string format_replay_macro(const MacroOptions& o);
/// A string for a macro command argument, in double quotes. AnyBody paths
/// keep their backslashes as they are (the console log echoes `load
/// "D:\repos\..."`); a double quote inside is written \" (the escape
/// AnyScript strings use, docs/anyscript.md 9.4).
std::string macro_quote(const std::string& s);

/// Rewrites every `nStep = <number>;` and `nStep = DesignVar(<number>);` of an
/// AnyScript main file (comments and strings are left alone). Returns the new
/// text and how many were changed.
struct NStepRewrite {
    std::string text;
    int count = 0;
    std::vector<int> lines;  ///< 1-based line of each change
};
NStepRewrite rewrite_nstep(const std::string& text, long n);

/// Where AnyBodyCon is, and how to start it.
struct AnyBodyCon {
    std::string path;                   ///< the console program
    std::vector<std::string> launcher;  ///< e.g. {"/usr/bin/wine"} for a Windows .exe on Linux; empty = run directly
    std::string found_by;               ///< "--anybodycon", "ROSEMOTION_ANYBODYCON", "PATH", "Wine prefix ..."
};
/// Looks for AnyBodyCon: the configured path (the --anybodycon option), then
/// $ROSEMOTION_ANYBODYCON, then AnyBodyCon / anybodycon / AnyBodyCon.exe in
/// PATH, then "<prefix>/drive_c/Program Files/AnyBody Technology/*/AnyBodyCon.exe"
/// for $WINEPREFIX and ~/.wine. A .exe needs wine (in PATH) on Linux.
/// `searched` receives what was tried, for the message when nothing is found.
/// Throws std::runtime_error for a configured path that is not an executable
/// file, or a .exe without wine.
std::optional<AnyBodyCon> find_anybodycon(const std::string& configured, std::vector<std::string>* searched);

/// The argument vector: [launcher...] path -m MACRO /deb 0 /ni (the macro
/// named relative to the working folder, which is the macro's folder).
std::vector<std::string> anybodycon_argv(const AnyBodyCon& con, const std::string& macro_name);

/// How to run AnyBodyCon on `macro_name` in `model_dir` as a child process
/// (util/process.hpp): the argument vector above, the model folder as the
/// working folder, stderr merged into stdout (the log keeps AnyBodyCon's
/// order), the time limit (0: none). The caller adds its callbacks
/// (on_line / on_output stream the log from the runner's reader thread) and
/// calls Process::start(); Process::cancel() stops AnyBodyCon and its
/// children. Used by `anybody run` and the editor's AnyBody panel.
ProcessOptions anybodycon_process(const AnyBodyCon& con, const std::string& macro_name, const std::string& model_dir,
                                  double timeout_s);

/// What AnyBodyCon's exit status means (docs/anyscript.md 9.9: -22 / 234 no
/// licence; other non-zero = failure).
std::string describe_anybodycon_exit(int code);

}  // namespace rosemotion
