// Running another program as a child process: an argument vector (never a
// shell), a working folder, its own process group, stdout and stderr
// streamed line by line from a reader thread, cancel, a time limit, and the
// exit status or signal.
//
// No signal handler is installed by this library, ever: a program that wants
// Ctrl-C to stop the child installs its own handler and calls
// Process::cancel() (see `rosemotion anybody run`, app/cli/cmd_anybody.cpp).
//
// Threading contract of Process:
// - start(), cancel(), wait(), wait_for(), running(), result(), pid(),
//   take_lines() and the destructor may be called from any thread, also
//   concurrently (cancel() from a UI thread while another waits);
// - on_output, on_line and on_exit run on the process's own reader thread,
//   in order: every on_output/on_line of the run, then on_exit once. They
//   must not call wait() or the destructor of their own Process (that would
//   wait for themselves); cancel() and take_lines() are fine. A slow callback
//   only slows the reading (the child blocks when its pipe is full).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace rosemotion {

enum class OutputStream { Stdout, Stderr };

/// One line of output, without its line end ("\n", or "\r\n": the '\r' is
/// removed too). The last line may lack a line end; a line longer than
/// ProcessOptions::max_line_bytes arrives in pieces of that size, the last
/// one holding the rest (2,500 bytes at 1,000: 1,000, 1,000, 500).
struct OutputLine {
    OutputStream stream = OutputStream::Stdout;
    std::string text;
    double t_s = 0;  ///< seconds since the start when it was read
};

struct ProcessResult {
    bool started = false;  ///< false: the program could not be executed (start_error says why)
    std::string start_error;
    bool timed_out = false;  ///< it was stopped at the time limit
    bool cancelled = false;  ///< cancel() stopped it
    bool killed = false;     ///< SIGKILL was needed (it outlived the grace period after SIGTERM)
    int exit_code = -1;      ///< its exit status (0..255), when it exited
    int signal = 0;          ///< the signal that ended it, when one did
    double seconds = 0;      ///< wall time from start to its end
    long pid = 0;
    std::int64_t lines = 0;  ///< lines delivered (both streams)
    std::int64_t bytes = 0;  ///< output bytes read (both streams)
};

struct ProcessOptions {
    std::vector<std::string> argv;  ///< argv[0] is the program (a path, or a name looked up in PATH)
    std::string cwd;                ///< working folder; empty = ours
    double timeout_s = 0;           ///< 0 = no limit; otherwise stopped as by cancel() at the limit
    double kill_grace_s = 2.0;      ///< after SIGTERM to the group, SIGKILL to the group this much later
    /// stderr into the same pipe as stdout (the order the child wrote them
    /// in is kept; every line is tagged Stdout).
    bool merge_stderr = false;
    /// After the child exited, read what is left for at most this long (a
    /// grandchild may hold the pipes open), then whatever is left of its
    /// process group is killed (SIGKILL) before the child is reaped.
    double drain_after_exit_s = 0.5;
    bool kill_group_after_exit = true;
    std::size_t max_line_bytes = 1 << 20;
    /// Raw output as read (not split at lines). Reader thread.
    std::function<void(OutputStream, std::string_view)> on_output;
    /// Each line. Reader thread. Without it, lines are queued for take_lines().
    std::function<void(const OutputLine&)> on_line;
    /// Once, after the last output. Reader thread.
    std::function<void(const ProcessResult&)> on_exit;
};

class Process {
public:
    Process() = default;
    /// Stops a child that still runs (as cancel()) and waits for it.
    ~Process();
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    /// Starts the program in a process group of its own with stdin from
    /// /dev/null, and returns at once (false, with result().start_error,
    /// when it cannot be executed: not found, not executable, no such
    /// folder). Call once.
    bool start(ProcessOptions options);
    /// Asks the child to stop: SIGTERM to its process group now, SIGKILL to
    /// the group kill_grace_s later if the child is still there. Returns at
    /// once; idempotent; no-op once it ended.
    void cancel();
    /// Waits until the child has ended and its output is read (on_exit has
    /// returned); returns the result.
    const ProcessResult& wait();
    /// As wait(), at most `seconds`; true when it has ended.
    bool wait_for(double seconds);
    bool running() const;
    /// Valid once ended (or after a failed start).
    const ProcessResult& result() const { return result_; }
    long pid() const { return pid_; }
    /// Lines read since the last call (only when no on_line callback was given).
    std::vector<OutputLine> take_lines();

private:
    void reader_main();
    void deliver(OutputStream s, const char* data, std::size_t n, std::string& partial, double t);
    void emit_line(OutputStream s, std::string text, double t);

    ProcessOptions options_;
    long pid_ = 0;
    int out_fd_ = -1, err_fd_ = -1;
    std::int64_t start_ns_ = 0;
    std::thread reader_;
    std::atomic<bool> cancel_requested_{false};
    mutable std::mutex mutex_;
    std::mutex join_mutex_;  // wait() from several threads joins once
    std::condition_variable done_cv_;
    bool done_ = false;               // under mutex_
    std::vector<OutputLine> queued_;  // under mutex_
    ProcessResult result_;            // written by the reader thread before done_; read after
};

/// Options of the blocking run_child().
struct ChildOptions {
    std::vector<std::string> argv;  ///< argv[0] is the program (a path, or a name looked up in PATH)
    std::string cwd;                ///< working folder; empty = ours
    double timeout_s = 0;           ///< 0 = no limit; otherwise SIGTERM at the limit, SIGKILL 2 s later
    /// Called with each piece of output (stdout and stderr together, in the
    /// order written) as it is read (not split at lines), on the reader thread.
    std::function<void(std::string_view)> on_output;
    /// When set, polled every 50 ms: true cancels the child (how a CLI
    /// forwards its own Ctrl-C).
    std::function<bool()> should_cancel;
};

using ChildResult = ProcessResult;

/// Runs the program (as Process, stderr merged into stdout) and waits for it.
/// Never throws for a program that cannot be run: `started` is false and
/// start_error names it (not found, not executable).
ChildResult run_child(const ChildOptions& options);

/// Starts a program and does not wait for it (a GUI opened for the user):
/// a session of its own, stdin/stdout/stderr on /dev/null. Returns "" when it
/// started, else why not.
std::string spawn_detached(const std::vector<std::string>& argv, const std::string& cwd);

/// The program a Process would execute for `name`: itself when it contains a
/// '/', else the first executable match in PATH; empty when none.
std::string find_in_path(const std::string& name);

/// A command line for people to read or paste into a POSIX shell: each
/// argument single-quoted when it holds anything but [A-Za-z0-9_./=:,+-@%].
std::string shell_quote_for_display(const std::vector<std::string>& argv);

}  // namespace rosemotion
