// Child processes (process.hpp): posix_spawn into a process group of its
// own, a reader thread per child, no signal handlers.
#include "util/process.hpp"

#include <spawn.h>
#include <time.h>
#include <algorithm>
#include <stdexcept>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace rosemotion {

namespace {

bool is_executable_file(const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::string find_in_path(const std::string& name) {
    if (name.empty()) return {};
    if (name.find('/') != std::string::npos) return is_executable_file(name) ? name : std::string();
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
    std::size_t start = 0;
    while (start <= dirs.size()) {
        std::size_t end = dirs.find(':', start);
        if (end == std::string::npos) end = dirs.size();
        std::string dir = dirs.substr(start, end - start);
        if (dir.empty()) dir = ".";
        std::string cand = dir + "/" + name;
        if (is_executable_file(cand)) return cand;
        start = end + 1;
    }
    return {};
}

std::string shell_quote_for_display(const std::vector<std::string>& argv) {
    std::string out;
    for (const auto& a : argv) {
        if (!out.empty()) out += ' ';
        bool plain = !a.empty();
        for (unsigned char c : a)
            if (!(std::isalnum(c) || std::strchr("_./=:,+-@%", c))) plain = false;
        if (plain) {
            out += a;
            continue;
        }
        out += '\'';
        for (char c : a) {
            if (c == '\'')
                out += "'\\''";
            else
                out += c;
        }
        out += '\'';
    }
    return out;
}

namespace {

std::int64_t now_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// posix_spawn attributes and file actions, released on every path.
struct SpawnSetup {
    posix_spawnattr_t attr;
    posix_spawn_file_actions_t actions;
    SpawnSetup() {
        posix_spawnattr_init(&attr);
        posix_spawn_file_actions_init(&actions);
    }
    ~SpawnSetup() {
        posix_spawn_file_actions_destroy(&actions);
        posix_spawnattr_destroy(&attr);
    }
};

}  // namespace

Process::~Process() {
    if (reader_.joinable()) {
        cancel();
        wait();
    }
}

bool Process::start(ProcessOptions o) {
    if (reader_.joinable() || pid_ != 0) throw std::logic_error("Process::start called twice");
    options_ = std::move(o);
    result_ = ProcessResult{};
    auto fail = [&](std::string why) {
        result_.start_error = std::move(why);
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = true;
        return false;
    };
    if (options_.argv.empty() || options_.argv[0].empty()) return fail("no program given");
    std::string program = find_in_path(options_.argv[0]);
    if (program.empty())
        return fail(
            options_.argv[0] + ": " +
            (options_.argv[0].find('/') != std::string::npos ? "no such executable file" : "not found in PATH"));
    if (program[0] != '/') {
        // The child changes folder before exec: a relative program path must not depend on it.
        char cwd[4096];
        if (::getcwd(cwd, sizeof cwd)) program = std::string(cwd) + "/" + program;
    }
    if (!options_.cwd.empty()) {
        struct stat st {};
        const int e = ::stat(options_.cwd.c_str(), &st) != 0 ? errno : S_ISDIR(st.st_mode) ? 0 : ENOTDIR;
        if (e != 0) return fail("cannot enter folder " + options_.cwd + ": " + std::strerror(e));
    }
    int out_pipe[2] = {-1, -1}, err_pipe[2] = {-1, -1};
    if (::pipe2(out_pipe, O_CLOEXEC) != 0) return fail(std::string("pipe: ") + std::strerror(errno));
    if (!options_.merge_stderr && ::pipe2(err_pipe, O_CLOEXEC) != 0) {
        const int e = errno;
        ::close(out_pipe[0]);
        ::close(out_pipe[1]);
        return fail(std::string("pipe: ") + std::strerror(e));
    }
    std::vector<char*> args;
    for (const auto& a : options_.argv) args.push_back(const_cast<char*>(a.c_str()));
    args[0] = const_cast<char*>(program.c_str());
    args.push_back(nullptr);

    SpawnSetup sp;
    // Own process group; no blocked signals; default dispositions for the
    // signals a parent may ignore or catch.
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (int sig : {SIGINT, SIGTERM, SIGPIPE, SIGQUIT, SIGHUP, SIGCHLD}) sigaddset(&defaults, sig);
    posix_spawnattr_setflags(&sp.attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    posix_spawnattr_setpgroup(&sp.attr, 0);
    posix_spawnattr_setsigmask(&sp.attr, &none);
    posix_spawnattr_setsigdefault(&sp.attr, &defaults);
    posix_spawn_file_actions_addopen(&sp.actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&sp.actions, out_pipe[1], 1);
    posix_spawn_file_actions_adddup2(&sp.actions, options_.merge_stderr ? out_pipe[1] : err_pipe[1], 2);
    if (!options_.cwd.empty()) posix_spawn_file_actions_addchdir_np(&sp.actions, options_.cwd.c_str());

    start_ns_ = now_ns();
    pid_t pid = 0;
    const int rc = ::posix_spawn(&pid, program.c_str(), &sp.actions, &sp.attr, args.data(), environ);
    ::close(out_pipe[1]);
    if (err_pipe[1] >= 0) ::close(err_pipe[1]);
    if (rc != 0) {
        ::close(out_pipe[0]);
        if (err_pipe[0] >= 0) ::close(err_pipe[0]);
        return fail("cannot run " + program + ": " + std::strerror(rc));
    }
    pid_ = pid;
    result_.pid = pid;
    result_.started = true;
    out_fd_ = out_pipe[0];
    err_fd_ = err_pipe[0];
    for (int fd : {out_fd_, err_fd_})
        if (fd >= 0) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    reader_ = std::thread([this] { reader_main(); });
    return true;
}

void Process::cancel() { cancel_requested_.store(true, std::memory_order_release); }

bool Process::running() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pid_ != 0 && !done_;
}

const ProcessResult& Process::wait() {
    {
        std::unique_lock<std::mutex> lock(mutex_);
        done_cv_.wait(lock, [this] { return done_; });
    }
    std::lock_guard<std::mutex> lock(join_mutex_);
    if (reader_.joinable() && reader_.get_id() != std::this_thread::get_id()) reader_.join();
    return result_;
}

bool Process::wait_for(double seconds) {
    std::unique_lock<std::mutex> lock(mutex_);
    return done_cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_; });
}

std::vector<OutputLine> Process::take_lines() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<OutputLine> out;
    out.swap(queued_);
    return out;
}

void Process::emit_line(OutputStream s, std::string text, double t) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    ++result_.lines;
    OutputLine line{s, std::move(text), t};
    if (options_.on_line) {
        options_.on_line(line);
    } else {
        std::lock_guard<std::mutex> lock(mutex_);
        queued_.push_back(std::move(line));
    }
}

void Process::deliver(OutputStream s, const char* data, std::size_t n, std::string& partial, double t) {
    result_.bytes += static_cast<std::int64_t>(n);
    if (options_.on_output) options_.on_output(s, std::string_view(data, n));
    const std::size_t cap = std::max<std::size_t>(1, options_.max_line_bytes);
    // A long line goes out in pieces of `cap` bytes, each as soon as more of
    // the line follows it; the line end sends the rest (1..cap bytes). The
    // pieces are then the same however the pipe's reads cut the output (a
    // line and its end read at once, or apart).
    auto add = [&](const char* p, std::size_t len) {
        partial.append(p, len);
        while (partial.size() > cap) {
            emit_line(s, partial.substr(0, cap), t);
            partial.erase(0, cap);
        }
    };
    std::size_t start = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (data[i] != '\n') continue;
        add(data + start, i - start);
        emit_line(s, std::move(partial), t);
        partial.clear();
        start = i + 1;
    }
    add(data + start, n - start);
}

// The reader thread: reads both pipes, watches the child (without reaping it
// until its group is dealt with), applies cancel and the time limit.
void Process::reader_main() {
    pthread_setname_np(pthread_self(), "rm-process");
    const pid_t pid = static_cast<pid_t>(pid_);
    std::string partial_out, partial_err;
    bool exited = false, term_sent = false, kill_sent = false;
    std::int64_t exited_at = 0, term_at = 0;
    const auto grace_ns = static_cast<std::int64_t>(options_.kill_grace_s * 1e9);
    const auto limit_ns = static_cast<std::int64_t>(options_.timeout_s * 1e9);
    const auto drain_ns = static_cast<std::int64_t>(options_.drain_after_exit_s * 1e9);
    char buf[65536];
    for (;;) {
        struct pollfd fds[2];
        nfds_t nfds = 0;
        if (out_fd_ >= 0) fds[nfds++] = {out_fd_, POLLIN, 0};
        if (err_fd_ >= 0) fds[nfds++] = {err_fd_, POLLIN, 0};
        if (nfds == 0 && exited) break;
        ::poll(fds, nfds, 20);
        const double t = static_cast<double>(now_ns() - start_ns_) * 1e-9;
        for (nfds_t i = 0; i < nfds; ++i) {
            if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            int& fd = fds[i].fd == out_fd_ ? out_fd_ : err_fd_;
            const OutputStream s = &fd == &out_fd_ ? OutputStream::Stdout : OutputStream::Stderr;
            for (;;) {
                const ssize_t got = ::read(fd, buf, sizeof buf);
                if (got > 0) {
                    deliver(s, buf, static_cast<std::size_t>(got),
                            s == OutputStream::Stdout ? partial_out : partial_err, t);
                    if (static_cast<std::size_t>(got) < sizeof buf) break;
                    continue;
                }
                if (got < 0 && errno == EINTR) continue;
                if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
                ::close(fd);  // end of file (or a read error)
                fd = -1;
                break;
            }
        }
        const std::int64_t now = now_ns();
        if (!exited) {
            siginfo_t info{};
            if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
                info.si_pid == pid) {
                exited = true;
                exited_at = now;
            }
        }
        if (!exited) {
            const bool cancel = cancel_requested_.load(std::memory_order_acquire);
            const bool late = limit_ns > 0 && now - start_ns_ >= limit_ns;
            if (!term_sent && (cancel || late)) {
                if (late && !cancel)
                    result_.timed_out = true;
                else
                    result_.cancelled = true;
                ::kill(-pid, SIGTERM);
                term_sent = true;
                term_at = now;
            }
            if (term_sent && !kill_sent && now - term_at >= grace_ns) {
                ::kill(-pid, SIGKILL);
                kill_sent = true;
                result_.killed = true;
            }
        } else if (now - exited_at >= drain_ns) {
            break;  // the child is gone but a grandchild holds the pipes: stop reading (it is killed below)
        }
    }
    for (int* fd : {&out_fd_, &err_fd_})
        if (*fd >= 0) {
            ::close(*fd);
            *fd = -1;
        }
    // The child is a zombie now (its pid cannot be reused): what is left of
    // its process group goes with it.
    if (options_.kill_group_after_exit) ::kill(-pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    const double t = static_cast<double>(now_ns() - start_ns_) * 1e-9;
    if (!partial_out.empty()) emit_line(OutputStream::Stdout, std::move(partial_out), t);
    if (!partial_err.empty()) emit_line(OutputStream::Stderr, std::move(partial_err), t);
    result_.seconds = t;
    if (WIFEXITED(status)) result_.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result_.signal = WTERMSIG(status);
    if (options_.on_exit) options_.on_exit(result_);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = true;
    }
    done_cv_.notify_all();
}

ChildResult run_child(const ChildOptions& o) {
    ProcessOptions po;
    po.argv = o.argv;
    po.cwd = o.cwd;
    po.timeout_s = o.timeout_s;
    po.merge_stderr = true;
    if (o.on_output) po.on_output = [&o](OutputStream, std::string_view piece) { o.on_output(piece); };
    po.on_line = [](const OutputLine&) {};  // the pieces are what the caller wants
    Process p;
    if (!p.start(std::move(po))) return p.result();
    while (!p.wait_for(0.05))
        if (o.should_cancel && o.should_cancel()) p.cancel();
    return p.wait();
}

std::string spawn_detached(const std::vector<std::string>& argv, const std::string& cwd) {
    if (argv.empty()) return "no program given";
    std::string program = find_in_path(argv[0]);
    if (program.empty()) return argv[0] + ": not found";
    if (program[0] != '/') {
        char here[4096];
        if (::getcwd(here, sizeof here)) program = std::string(here) + "/" + program;
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args[0] = const_cast<char*>(program.c_str());
    args.push_back(nullptr);
    pid_t pid = ::fork();
    if (pid < 0) return std::string("fork: ") + std::strerror(errno);
    if (pid == 0) {
        // Double fork: the program is re-parented to init and never becomes our zombie.
        ::setsid();
        if (::fork() != 0) ::_exit(0);
        int null = ::open("/dev/null", O_RDWR);
        if (null >= 0) {
            ::dup2(null, 0);
            ::dup2(null, 1);
            ::dup2(null, 2);
        }
        if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(127);
        ::execv(program.c_str(), args.data());
        ::_exit(127);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    return {};
}

}  // namespace rosemotion
