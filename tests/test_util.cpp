#include "test_util.hpp"

#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace testutil {

std::string data(const std::string& rel) { return std::string(ROSEMOTION_TEST_DATA) + "/" + rel; }

namespace {

// The running test case's name, kept by a doctest listener: scratch folders
// are per test case, so cases that ctest runs in parallel (each its own
// process) never share one even when they ask for the same name.
std::string g_test_case = "no-test-case";
int g_test_cases_run = 0;

struct TestCaseNameListener : doctest::IReporter {
    explicit TestCaseNameListener(const doctest::ContextOptions&) {}
    void report_query(const doctest::QueryData&) override {}
    void test_run_start() override {}
    void test_run_end(const doctest::TestRunStats& stats) override {
        g_test_cases_run = static_cast<int>(stats.numTestCasesPassingFilters);
    }
    void test_case_start(const doctest::TestCaseData& tc) override { g_test_case = tc.m_name; }
    void test_case_reenter(const doctest::TestCaseData&) override {}
    void test_case_end(const doctest::CurrentTestCaseStats&) override {}
    void test_case_exception(const doctest::TestCaseException&) override {}
    void subcase_start(const doctest::SubcaseSignature&) override {}
    void subcase_end() override {}
    void log_assert(const doctest::AssertData&) override {}
    void log_message(const doctest::MessageData&) override {}
    void test_case_skipped(const doctest::TestCaseData&) override {}
};
REGISTER_LISTENER("rosemotion-test-case-name", 1, TestCaseNameListener);

// A folder name for a test case name: letters, digits, '.', '_' and '-'
// kept, runs of anything else one '-', at most 60 characters (then a hash
// of the whole name keeps it unique).
std::string folder_name(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
        bool keep = std::isalnum(c) || c == '.' || c == '_' || c == '-';
        if (keep)
            out += static_cast<char>(c);
        else if (!out.empty() && out.back() != '-')
            out += '-';
    }
    while (!out.empty() && out.back() == '-') out.pop_back();
    if (out.size() > 60) {
        char hash[20];
        std::snprintf(hash, sizeof hash, "-%016zx", std::hash<std::string>{}(s));
        out = out.substr(0, 60) + hash;
    }
    return out.empty() ? "unnamed" : out;
}

}  // namespace

int test_cases_run() { return g_test_cases_run; }

std::string scratch_dir(const std::string& name) {
    fs::path p = fs::path(ROSEMOTION_BINARY_DIR) / "test-scratch" / folder_name(g_test_case) / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

std::string exe() { return ROSEMOTION_EXE; }

static std::string slurp_fd(int fd) {
    std::string s;
    char buf[65536];
    for (;;) {
        ssize_t n = read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        s.append(buf, static_cast<std::size_t>(n));
    }
    return s;
}

namespace {

// fork + exec with the output in files; `fsize` > 0 sets RLIMIT_FSIZE.
pid_t start(const std::vector<std::string>& argv, const std::string& out, const std::string& err,
            unsigned long long fsize) {
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int in = open("/dev/null", O_RDONLY);
        dup2(o, 1);
        dup2(e, 2);
        dup2(in, 0);
        if (fsize > 0) {
            std::signal(SIGXFSZ, SIG_IGN);  // kept across exec: write() returns EFBIG instead
            rlimit rl{static_cast<rlim_t>(fsize), static_cast<rlim_t>(fsize)};
            setrlimit(RLIMIT_FSIZE, &rl);
        }
        std::vector<char*> args;
        for (auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execvp(args[0], args.data());
        _exit(127);
    }
    return pid;
}

RunResult run_captured(const std::vector<std::string>& argv, unsigned long long fsize) {
    RunResult r;
    std::string dir = scratch_dir("run-capture-" + std::to_string(getpid()));
    std::string out = dir + "/out", err = dir + "/err";
    r.exit_code = wait_exit(start(argv, out, err, fsize));
    int fd = open(out.c_str(), O_RDONLY);
    r.out = slurp_fd(fd);
    close(fd);
    fd = open(err.c_str(), O_RDONLY);
    r.err = slurp_fd(fd);
    close(fd);
    // In the sanitizer builds a child's report makes it exit 1 (ASan, LSan,
    // UBSan with halt_on_error); the tests check exit codes, not stderr, so
    // the report goes to the test's own output, which ctest shows.
    for (const char* mark :
         {"ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:", "WARNING: ThreadSanitizer"})
        if (r.err.find(mark) != std::string::npos) {
            std::fprintf(stderr, "%s exited %d with a sanitizer report:\n%s\n", argv.front().c_str(), r.exit_code,
                         r.err.c_str());
            break;
        }
    return r;
}

}  // namespace

pid_t spawn(const std::vector<std::string>& argv, const std::string& out, const std::string& err) {
    return start(argv, out, err, 0);
}

int wait_exit(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

RunResult run(const std::vector<std::string>& argv) { return run_captured(argv, 0); }

RunResult run_with_file_limit(const std::vector<std::string>& argv, unsigned long long fsize) {
    return run_captured(argv, fsize);
}

std::vector<std::string> list_dir(const std::string& dir, const std::string& suffix) {
    std::vector<std::string> v;
    for (auto& e : fs::directory_iterator(dir)) {
        std::string p = e.path().string();
        if (suffix.empty() ||
            (p.size() >= suffix.size() && p.compare(p.size() - suffix.size(), suffix.size(), suffix) == 0))
            v.push_back(p);
    }
    std::sort(v.begin(), v.end());
    return v;
}

}  // namespace testutil
