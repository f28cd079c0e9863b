// Driving AnyBody: operations, macros, the nStep rewrite, finding AnyBodyCon,
// the child-process runner, and `rosemotion anybody run` end to end against
// the stand-in AnyBodyCon built by the tests (tests/tools/fake_anybodycon.cpp),
// in a model folder whose path has spaces, quotes and non-ASCII letters.
#include "test_util.hpp"

#include "anybody/anybody_results.hpp"
#include "anybody/anybody_run.hpp"
#include "formats/anyscript/anyscript_cut.hpp"
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/anyscript/anyscript_writer.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"
#include "util/process.hpp"

#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

using namespace rosemotion;
using testutil::run;
namespace fs = std::filesystem;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");
const std::string kH5 = testutil::data("corpus/anybody/test.anydata.h5");
const std::string kFake = ROSEMOTION_FAKE_ANYBODYCON;

const char* const kMain =
    "// A hand model's main file (test copy)\n"
    "Main = {\n"
    "  // nStep = 3; in a comment stays\n"
    "  AnyBodyStudy Study = {\n"
    "    tEnd = 1.0;\n"
    "    nStep = 150;\n"
    "  };\n"
    "  AnyString Note = \"nStep = 7;\";\n"
    "  AnyBodyStudy Other = { nStep = DesignVar(20); };\n"
    "};\n";

// Environment variables for one scope.
struct Env {
    std::map<std::string, std::optional<std::string>> saved;
    void set(const std::string& k, const std::string& v) {
        remember(k);
        ::setenv(k.c_str(), v.c_str(), 1);
    }
    void unset(const std::string& k) {
        remember(k);
        ::unsetenv(k.c_str());
    }
    void remember(const std::string& k) {
        if (saved.count(k)) return;
        const char* v = std::getenv(k.c_str());
        saved[k] = v ? std::optional<std::string>(v) : std::nullopt;
    }
    ~Env() {
        for (auto& [k, v] : saved) {
            if (v)
                ::setenv(k.c_str(), v->c_str(), 1);
            else
                ::unsetenv(k.c_str());
        }
    }
};

std::map<std::string, std::vector<std::string>> read_record(const std::string& path) {
    std::map<std::string, std::vector<std::string>> rec;
    std::istringstream in(read_file(path));
    std::string line;
    while (std::getline(in, line)) {
        if (line == "macro:") {
            std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            rec["macro"].push_back(rest);
            break;
        }
        auto c = line.find(": ");
        rec[line.substr(0, c)].push_back(line.substr(c + 2));
    }
    return rec;
}

// A model folder with an awkward name; returns the main file.
std::string make_model(const std::string& test) {
    fs::path dir = fs::path(testutil::scratch_dir(test)) / "Hand \"model\" Größe";
    fs::create_directories(dir);
    std::string main = (dir / "HAND Main.any").string();
    write_file_atomic(main, kMain);
    return main;
}

}  // namespace

TEST_CASE("anybody run: operations, macros and quoting") {
    auto ops = parse_anybody_ops("dump, load,inverse-dynamics");
    REQUIRE(ops.size() == 3);
    CHECK(ops[0] == AnyBodyOp::Load);
    CHECK(ops[1] == AnyBodyOp::InverseDynamics);
    CHECK(ops[2] == AnyBodyOp::Dump);
    CHECK_THROWS_WITH_AS(parse_anybody_ops("load,kinematic"), doctest::Contains("unknown operation \"kinematic\""),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_anybody_ops("load,dump,dump"), doctest::Contains("given twice"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_anybody_ops("kinematics"), doctest::Contains("must include load"),
                         std::invalid_argument);

    MacroOptions mo;
    mo.main_file = "HAND Main.any";
    mo.output_h5 = "Output/a \"b\".anydata.h5";
    mo.ops = default_anybody_ops();
    CHECK(format_run_macro(mo) ==
          "load \"HAND Main.any\"\n"
          "operation Main.Study.InitialConditions\nrun\n"
          "operation Main.Study.Kinematics\nrun\n"
          "operation Main.Study.InverseDynamics\nrun\n"
          "classoperation Main.Study.Output.JointAngleOutputs \"Dump\"\n"
          "classoperation Main.Study.nStep \"Dump\"\n"
          "classoperation Main.HumanModel.Mannequin.Posture.Right \"Dump\"\n"
          "classoperation Main.Study.Output \"Save data\" --type=\"Deep\" --file=\"Output/a \\\"b\\\".anydata.h5\"\n"
          "exit\n");
    mo.ops = parse_anybody_ops("load,kinematics");
    mo.study = "Main.HumanModel.Study";
    CHECK(format_run_macro(mo) == "load \"HAND Main.any\"\noperation Main.HumanModel.Study.Kinematics\nrun\nexit\n");
    CHECK(format_replay_macro(mo) ==
          "load \"HAND Main.any\"\n"
          "classoperation Main.HumanModel.Study.Output \"Load data\" --file=\"Output/a \\\"b\\\".anydata.h5\"\n"
          "operation Main.HumanModel.Study.ReplayKinematics\nrun\n");
    CHECK(macro_quote("C:\\Models\\HAND.Main.any") == "\"C:\\Models\\HAND.Main.any\"");
}

TEST_CASE("anybody run: nStep is rewritten in statements, not in comments or strings") {
    NStepRewrite r = rewrite_nstep(kMain, 412);
    CHECK(r.count == 2);
    CHECK(r.lines == std::vector<int>{6, 9});
    std::string want = kMain;
    want.replace(want.find("nStep = 150;"), 12, "nStep = 412;");
    want.replace(want.find("DesignVar(20)"), 13, "DesignVar(412)");
    CHECK(r.text == want);
    CHECK(rewrite_nstep("nStep=5;nStepX = 4; MynStep = 3; nStep\n  =\n  1e2 ;", 9).text ==
          "nStep=9;nStepX = 4; MynStep = 3; nStep\n  =\n  9 ;");
    CHECK(rewrite_nstep("nStep = N_STEP;", 9).count == 0);  // an expression: left alone
    CHECK(rewrite_nstep("/* nStep = 1; */ x = \"a\\\" nStep = 2;\";", 9).count == 0);
}

TEST_CASE("anybody run: finding AnyBodyCon") {
    Env env;
    std::string dir = testutil::scratch_dir("anybodycon-find");
    env.set("PATH", dir + "/bin");
    env.set("HOME", dir + "/home");
    env.unset("WINEPREFIX");
    env.unset("ROSEMOTION_ANYBODYCON");
    std::vector<std::string> searched;
    CHECK(!find_anybodycon("", &searched));
    CHECK(searched.size() >= 4);
    CHECK_THROWS_WITH_AS(find_anybodycon(dir + "/nope", nullptr), doctest::Contains("no such file"),
                         std::runtime_error);
    write_file_atomic(dir + "/plain.txt", "not a program");
    CHECK_THROWS_WITH_AS(find_anybodycon(dir + "/plain.txt", nullptr), doctest::Contains("not an executable"),
                         std::runtime_error);
    auto c = find_anybodycon(kFake, nullptr);
    REQUIRE(c);
    CHECK(c->launcher.empty());
    CHECK(anybodycon_argv(*c, "m.anymcr") == std::vector<std::string>{c->path, "-m", "m.anymcr", "/deb", "0", "/ni"});
    env.set("ROSEMOTION_ANYBODYCON", kFake);
    c = find_anybodycon("", nullptr);
    REQUIRE(c);
    CHECK(c->found_by == "ROSEMOTION_ANYBODYCON");
    env.unset("ROSEMOTION_ANYBODYCON");
    // A Windows install in a Wine prefix: found, and needs wine (not in this PATH).
    fs::path exe = fs::path(dir) / "home/.wine/drive_c/Program Files/AnyBody Technology/AnyBody.8.0/AnyBodyCon.exe";
    fs::create_directories(exe.parent_path());
    write_file_atomic(exe.string(), "MZ");
    CHECK_THROWS_WITH_AS(find_anybodycon("", nullptr), doctest::Contains("wine is not installed"), std::runtime_error);
    fs::create_directories(dir + "/bin");
    write_file_atomic(dir + "/bin/wine", "#!/bin/sh\n");
    fs::permissions(dir + "/bin/wine", fs::perms::owner_all);
    c = find_anybodycon("", nullptr);
    REQUIRE(c);
    CHECK(c->path == exe.string());
    CHECK(c->launcher == std::vector<std::string>{dir + "/bin/wine"});
}

TEST_CASE("child process: output streamed, exit codes, missing programs, time-out kills the group") {
    std::string seen;
    ChildOptions o;
    o.argv = {"/bin/sh", "-c", "echo out; echo err >&2; exit 3"};
    o.on_output = [&](std::string_view s) { seen.append(s); };
    ChildResult r = run_child(o);
    CHECK(r.started);
    CHECK(r.exit_code == 3);
    CHECK(seen.find("out\n") != std::string::npos);
    CHECK(seen.find("err\n") != std::string::npos);

    o.argv = {"/nonexistent/AnyBodyCon"};
    r = run_child(o);
    CHECK(!r.started);
    CHECK(r.start_error.find("/nonexistent/AnyBodyCon") != std::string::npos);

    o.argv = {"sh", "-c", "pwd"};
    std::string dir = testutil::scratch_dir("child \"cwd\" ü");
    o.cwd = dir;
    seen.clear();
    r = run_child(o);
    CHECK(r.exit_code == 0);
    CHECK(seen == fs::canonical(dir).string() + "\n");

    // A child that starts a grandchild and hangs: both are gone after the time-out.
    std::string pidfile = dir + "/grandchild.pid";
    o.argv = {"/bin/sh", "-c", "sleep 60 & echo $! > \"$0\"; wait", pidfile};
    o.cwd.clear();
    o.timeout_s = 0.5;
    r = run_child(o);
    CHECK(r.timed_out);
    CHECK(r.signal == SIGTERM);
    long grandchild = std::stol(read_file(pidfile));
    CHECK(::kill(static_cast<pid_t>(r.pid), 0) != 0);
    // The grandchild was in the child's group: killed too (it may linger as a zombie of init for a moment).
    bool gone = false;
    for (int i = 0; i < 100 && !gone; ++i) {
        std::string stat;
        try {
            stat = read_file("/proc/" + std::to_string(grandchild) + "/stat");
        } catch (...) {
            gone = true;
            break;
        }
        gone = stat.find(") Z") != std::string::npos;
        if (!gone) ::usleep(20000);
    }
    CHECK(gone);

    CHECK(shell_quote_for_display({"/a b/c", "-m", "it's", "x=1"}) == "'/a b/c' -m 'it'\\''s' x=1");
}

// ---- the asynchronous runner (util/process.hpp) ----------------------------------

namespace {

// Whether process `pid` is gone (or a zombie waiting for init), waiting up to 2 s.
bool gone(long pid) {
    for (int i = 0; i < 100; ++i) {
        std::string stat;
        try {
            stat = read_file("/proc/" + std::to_string(pid) + "/stat");
        } catch (...) {
            return true;
        }
        if (stat.find(") Z") != std::string::npos) return true;
        ::usleep(20000);
    }
    return false;
}

struct Collected {
    std::mutex m;
    std::vector<std::string> out, err;
    std::int64_t lines_at_exit = -1;
    int exits = 0;
};

ProcessOptions collecting(Collected& c, std::vector<std::string> argv) {
    ProcessOptions o;
    o.argv = std::move(argv);
    o.on_line = [&c](const OutputLine& l) {
        std::lock_guard<std::mutex> lock(c.m);
        (l.stream == OutputStream::Stdout ? c.out : c.err).push_back(l.text);
    };
    o.on_exit = [&c](const ProcessResult& r) {
        std::lock_guard<std::mutex> lock(c.m);
        c.lines_at_exit = static_cast<std::int64_t>(c.out.size() + c.err.size());
        ++c.exits;
        CHECK(r.lines == c.lines_at_exit);
    };
    return o;
}

// The signal disposition of SIGINT and SIGTERM (the runner must not change them).
std::pair<void (*)(int), void (*)(int)> stop_handlers() {
    struct sigaction a {
    }, b{};
    ::sigaction(SIGINT, nullptr, &a);
    ::sigaction(SIGTERM, nullptr, &b);
    return {a.sa_handler, b.sa_handler};
}

}  // namespace

TEST_CASE("process: stdout and stderr lines stream in order to a callback, exit code, no signal handlers") {
    const auto handlers = stop_handlers();
    Collected c;
    Process p;
    REQUIRE(
        p.start(collecting(c, {"/bin/sh", "-c",
                               "i=1; while [ $i -le 300 ]; do echo \"out $i\"; echo \"err $i\" >&2; i=$((i+1)); done; "
                               "printf 'crlf\\r\\n'; printf 'no line end'; exit 7"})));
    CHECK(p.pid() > 0);
    CHECK(stop_handlers() == handlers);  // while it runs
    const ProcessResult& r = p.wait();
    CHECK(stop_handlers() == handlers);
    CHECK(r.started);
    CHECK(r.exit_code == 7);
    CHECK(r.signal == 0);
    CHECK_FALSE(r.cancelled);
    CHECK_FALSE(r.timed_out);
    std::lock_guard<std::mutex> lock(c.m);
    REQUIRE(c.out.size() == 302);
    REQUIRE(c.err.size() == 300);
    for (int i = 1; i <= 300; ++i) {
        REQUIRE(c.out[static_cast<std::size_t>(i - 1)] == "out " + std::to_string(i));
        REQUIRE(c.err[static_cast<std::size_t>(i - 1)] == "err " + std::to_string(i));
    }
    CHECK(c.out[300] == "crlf");
    CHECK(c.out[301] == "no line end");
    CHECK(c.exits == 1);
    CHECK(c.lines_at_exit == 602);  // on_exit came after the last line
    CHECK(r.lines == 602);
}

TEST_CASE("process: 200 000 lines quickly, read with the poll API, long lines in pieces") {
    ProcessOptions o;
    o.argv = {"seq", "1", "200000"};
    Process p;
    REQUIRE(p.start(o));
    std::vector<OutputLine> lines;
    while (!p.wait_for(0.01)) {
        auto more = p.take_lines();
        lines.insert(lines.end(), more.begin(), more.end());
    }
    auto more = p.take_lines();
    lines.insert(lines.end(), more.begin(), more.end());
    CHECK(p.wait().exit_code == 0);
    REQUIRE(lines.size() == 200000);
    for (std::size_t i = 0; i < lines.size(); ++i) REQUIRE(lines[i].text == std::to_string(i + 1));
    for (std::size_t i = 1; i < lines.size(); ++i) REQUIRE(lines[i].t_s >= lines[i - 1].t_s);

    // The same pieces whether the line and its end come in two writes (tr,
    // then echo: two reads, or one if the reader is late) or in one (printf
    // of 2,501 bytes, one atomic pipe write: one read). A line of exactly
    // two pieces has no empty third.
    for (const char* script : {"head -c 2500 /dev/zero | tr '\\0' x; echo",
                               "x=$(head -c 2500 /dev/zero | tr '\\0' x); printf '%s\\n' \"$x\"",
                               "x=$(head -c 2000 /dev/zero | tr '\\0' x); printf '%s\\n' \"$x\"; echo end"}) {
        CAPTURE(script);
        ProcessOptions l;
        l.argv = {"/bin/sh", "-c", script};
        l.max_line_bytes = 1000;
        Process q;
        REQUIRE(q.start(l));
        q.wait();
        auto pieces = q.take_lines();
        std::vector<std::string> got;
        for (const OutputLine& piece : pieces) got.push_back(piece.text);
        const bool exact = std::string(script).find("2000") != std::string::npos;
        const std::vector<std::string> want =
            exact ? std::vector<std::string>{std::string(1000, 'x'), std::string(1000, 'x'), "end"}
                  : std::vector<std::string>{std::string(1000, 'x'), std::string(1000, 'x'), std::string(500, 'x')};
        CHECK(got == want);
    }
}

TEST_CASE("process: cancel stops the child's whole group, a grandchild included") {
    std::string dir = testutil::scratch_dir("process-cancel");
    Collected c;
    ProcessOptions o = collecting(c, {"/bin/sh", "-c", "sleep 60 & echo $!; wait"});
    Process p;
    REQUIRE(p.start(o));
    long grandchild = 0;
    for (int i = 0; i < 500 && !grandchild; ++i) {
        {
            std::lock_guard<std::mutex> lock(c.m);
            if (!c.out.empty()) grandchild = std::stol(c.out[0]);
        }
        ::usleep(10000);
    }
    REQUIRE(grandchild > 0);
    CHECK(p.running());
    CHECK_FALSE(p.wait_for(0.1));
    p.cancel();
    p.cancel();  // idempotent
    const ProcessResult& r = p.wait();
    CHECK_FALSE(p.running());
    CHECK(r.cancelled);
    CHECK_FALSE(r.timed_out);
    CHECK(r.signal == SIGTERM);
    CHECK(r.seconds < 5);
    CHECK(::kill(static_cast<pid_t>(r.pid), 0) != 0);
    CHECK(gone(grandchild));

    // A child that ignores SIGTERM: SIGKILL after the grace period.
    Collected c2;
    ProcessOptions stubborn =
        collecting(c2, {"/bin/sh", "-c", "trap '' TERM; echo ready; while :; do sleep 0.05; done"});
    stubborn.kill_grace_s = 0.3;
    Process s;
    REQUIRE(s.start(stubborn));
    for (int i = 0; i < 500; ++i) {
        {
            std::lock_guard<std::mutex> lock(c2.m);
            if (!c2.out.empty()) break;
        }
        ::usleep(10000);
    }
    const auto t0 = std::chrono::steady_clock::now();
    s.cancel();
    const ProcessResult& k = s.wait();
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(k.cancelled);
    CHECK(k.killed);
    CHECK(k.signal == SIGKILL);
    CHECK(took >= 0.25);
    CHECK(took < 3);
}

TEST_CASE("process: time limit, a child that closes its output and keeps running, a grandchild holding the pipe") {
    ProcessOptions o;
    o.argv = {"sleep", "30"};
    o.timeout_s = 0.3;
    Process p;
    REQUIRE(p.start(o));
    const ProcessResult& r = p.wait();
    CHECK(r.timed_out);
    CHECK_FALSE(r.cancelled);
    CHECK(r.signal == SIGTERM);
    CHECK(r.seconds >= 0.29);
    CHECK(r.seconds < 3);

    // Output closed at once, exit 0.5 s later: still running meanwhile, exit code kept.
    ProcessOptions closed;
    closed.argv = {"/bin/sh", "-c", "echo bye; exec >&- 2>&-; sleep 0.5; exit 4"};
    Process q;
    REQUIRE(q.start(closed));
    CHECK_FALSE(q.wait_for(0.25));
    CHECK(q.running());
    const ProcessResult& qr = q.wait();
    CHECK(qr.exit_code == 4);
    CHECK(qr.seconds >= 0.45);
    auto lines = q.take_lines();
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].text == "bye");

    // The child exits at once but its background grandchild keeps stdout open:
    // reading stops drain_after_exit_s later and the rest of the group is killed.
    ProcessOptions held;
    held.argv = {"/bin/sh", "-c", "sleep 30 & echo $!; exit 0"};
    held.drain_after_exit_s = 0.2;
    Process h;
    REQUIRE(h.start(held));
    const ProcessResult& hr = h.wait();
    CHECK(hr.exit_code == 0);
    CHECK(hr.seconds < 3);
    auto hl = h.take_lines();
    REQUIRE(hl.size() == 1);
    CHECK(gone(std::stol(hl[0].text)));
}

TEST_CASE("process: programs and folders that do not exist") {
    Process p;
    ProcessOptions o;
    o.argv = {"/nonexistent/AnyBodyCon"};
    CHECK_FALSE(p.start(o));
    CHECK_FALSE(p.result().started);
    CHECK(p.result().start_error == "/nonexistent/AnyBodyCon: no such executable file");
    CHECK_FALSE(p.running());
    Process q;
    o.argv = {"no-such-program-rosemotion"};
    CHECK_FALSE(q.start(o));
    CHECK(q.result().start_error == "no-such-program-rosemotion: not found in PATH");
    Process w;
    o.argv = {"/bin/true"};
    o.cwd = "/nonexistent/folder";
    CHECK_FALSE(w.start(o));
    CHECK(w.result().start_error.find("cannot enter folder /nonexistent/folder") == 0);
}

TEST_CASE("cli: anybody run forwards Ctrl-C to AnyBodyCon and its group (exit 130)") {
    Env env;
    std::string main = make_model("anybody-run-sigint");
    fs::path model = fs::path(main).parent_path();
    std::string record = (model.parent_path() / "record.txt").string();
    fs::remove(record);
    env.set("FAKE_ANYBODYCON_RECORD", record);
    env.set("FAKE_ANYBODYCON_SLEEP", "60");
    std::string out = (model.parent_path() / "out.txt").string(), err = (model.parent_path() / "err.txt").string();
    std::vector<std::string> argv{testutil::exe(), "anybody", "run",          "--main", main,
                                  "--from",        kPinch,    "--anybodycon", kFake};
    pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(o, 1);
        ::dup2(e, 2);
        std::vector<char*> args;
        for (auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        ::execv(args[0], args.data());
        ::_exit(127);
    }
    // Wait until the stand-in runs (it records its pid), then Ctrl-C us.
    long child = 0;
    for (int i = 0; i < 1000 && !child; ++i) {
        try {
            auto rec = read_record(record);
            if (!rec["pid"].empty() && !rec["macro"].empty()) child = std::stol(rec["pid"][0]);
        } catch (...) {}
        if (!child) ::usleep(20000);
    }
    REQUIRE(child > 0);
    ::kill(pid, SIGINT);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    CHECK(read_file(err).find("interrupted; AnyBodyCon was stopped") != std::string::npos);
    CHECK(gone(child));
}

TEST_CASE("cli: anybody run drives the stand-in AnyBodyCon end to end") {
    Env env;
    std::string main = make_model("anybody-run-e2e");
    fs::path model = fs::path(main).parent_path();
    std::string record = (model.parent_path() / "record.txt").string();
    env.set("FAKE_ANYBODYCON_RECORD", record);
    env.set("FAKE_ANYBODYCON_H5", kH5);

    auto r = run({testutil::exe(), "anybody", "run", "--main", main, "--from", kPinch, "--nstep", "frames",
                  "--anybodycon", kFake});
    INFO(r.out);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);

    // The files are what `convert --to anybody` writes.
    std::string ref_dir = testutil::scratch_dir("anybody-run-e2e-ref");
    REQUIRE(run({testutil::exe(), "convert", kPinch, ref_dir, "--to", "anybody"}).exit_code == 0);
    for (const char* f : {"Finger1.any", "Finger2.any", "Finger3.any", "Finger4.any", "Finger5.any", "Wrist.any",
                          "Elbow.any", "TimeSeries.any", "FingerLength.any"})
        CHECK_MESSAGE(read_file((model / "Model/InterpolVec" / f).string()) == read_file(ref_dir + "/" + f), f);
    int frames = static_cast<int>(read_anyscript(ref_dir + "/TimeSeries.any").find("TimeSerie")->value.numbers.size());

    // nStep: both statements set to the number of frames, the comment and the string unchanged.
    std::string text = read_file(main);
    CHECK(text.find("nStep = " + std::to_string(frames) + ";") != std::string::npos);
    CHECK(text.find("DesignVar(" + std::to_string(frames) + ")") != std::string::npos);
    CHECK(text.find("// nStep = 3; in a comment stays") != std::string::npos);
    CHECK(text.find("\"nStep = 7;\"") != std::string::npos);

    // What AnyBodyCon was given: argv, working folder, macro.
    auto rec = read_record(record);
    CHECK(rec["cwd"][0] == model.string());
    CHECK(rec["argv"] == std::vector<std::string>{kFake, "-m", "HAND Main.rosemotion.anymcr", "/deb", "0", "/ni"});
    CHECK(rec["macro"][0] == read_file((model / "HAND Main.rosemotion.anymcr").string()));
    CHECK(rec["macro"][0].find("load \"HAND Main.any\"\n") == 0);
    CHECK(rec["macro"][0].find("--file=\"Output/HAND Main.anydata.h5\"") != std::string::npos);

    // Its console output: streamed to us and saved beside the macro, and what it dumped reads back.
    std::string log_text = read_file((model / "HAND Main.rosemotion.log").string());
    CHECK(r.out.find(log_text) != std::string::npos);
    ConsoleLog log = parse_anybodycon_log(log_text, "log");
    REQUIRE(log.find("Main.Study.nStep"));
    CHECK(log.find("Main.Study.nStep")->value.number == frames);
    const LogEntry* mcp = log.find("Main.Study.Output.JointAngleOutputs.MCPFlexionVec");
    REQUIRE(mcp);  // printed over several lines by the stand-in
    CHECK(mcp->value.data == read_anyscript(ref_dir + "/Finger2.any").find("MCPFlexionVec")->value.numbers);

    // The study output it saved is found and read.
    fs::path h5 = model / "Output" / "HAND Main.anydata.h5";
    CHECK(read_file(h5.string()) == read_file(kH5));
    CHECK(r.out.find("study output: " + h5.string() + " (227 series") != std::string::npos);

    // --files with --range: the kept frames only, TimeSerie re-spaced, nStep N.
    r = run({testutil::exe(), "anybody", "run", "--main", main, "--files", ref_dir, "--range", "11:40", "--nstep", "30",
             "--anybodycon", kFake, "--ops", "load,kinematics,dump"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    auto ts = read_anyscript((model / "Model/InterpolVec/TimeSeries.any").string()).find("TimeSerie")->value.numbers;
    CHECK(ts.size() == 30);
    CHECK(read_anyscript((model / "Model/InterpolVec/Finger2.any").string()).find("MCPFlexionVec")->value.spelling[0] ==
          read_anyscript(ref_dir + "/Finger2.any").find("MCPFlexionVec")->value.spelling[10]);
    CHECK(read_file(ref_dir + "/TimeSeries.any") != read_file((model / "Model/InterpolVec/TimeSeries.any").string()));
    CHECK(read_file(main).find("nStep = 30;") != std::string::npos);
    rec = read_record(record);
    CHECK(rec["macro"][0] ==
          "load \"HAND Main.any\"\noperation Main.Study.Kinematics\nrun\n"
          "classoperation Main.Study.Output.JointAngleOutputs \"Dump\"\n"
          "classoperation Main.Study.nStep \"Dump\"\n"
          "classoperation Main.HumanModel.Mannequin.Posture.Right \"Dump\"\nexit\n");
}

TEST_CASE("cli: anybody run --ops ...,replay writes the replay macro and opens the AnyBody GUI beside AnyBodyCon") {
    Env env;
    std::string main = make_model("anybody-run-replay");
    fs::path model = fs::path(main).parent_path();
    fs::path bin = model.parent_path() / "AnyBody 8";
    fs::create_directories(bin);
    fs::copy_file(kFake, bin / "AnyBodyCon");
    std::string gui_record = (model.parent_path() / "gui.txt").string();
    // The "GUI": records its arguments and working folder.
    write_file_atomic((bin / "AnyBody").string(),
                      "#!/bin/sh\nout='" + gui_record +
                          "'\n{ pwd; for a in \"$@\"; do echo \"$a\"; done; } > \"$out.part\" && "
                          "mv \"$out.part\" \"$out\"\n");
    fs::permissions(bin / "AnyBody", fs::perms::owner_all);
    env.set("FAKE_ANYBODYCON_H5", kH5);
    auto r = run({testutil::exe(), "anybody", "run", "--main", main, "--from", kPinch, "--ops",
                  "replay,save-h5,load,inverse-dynamics", "--anybodycon", (bin / "AnyBodyCon").string()});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    fs::path replay = model / "HAND Main.rosemotion-replay.anymcr";
    CHECK(read_file(replay.string()) ==
          "load \"HAND Main.any\"\n"
          "classoperation Main.Study.Output \"Load data\" --file=\"Output/HAND Main.anydata.h5\"\n"
          "operation Main.Study.ReplayKinematics\nrun\n");
    for (int i = 0; i < 250 && !fs::exists(gui_record); ++i) ::usleep(20000);  // it runs detached
    REQUIRE(fs::exists(gui_record));
    CHECK(read_file(gui_record) == model.string() + "\n-m\nHAND Main.rosemotion-replay.anymcr\n");
}

TEST_CASE("cli: anybody run --dry-run, no AnyBodyCon, failures and time-out") {
    Env env;
    std::string main = make_model("anybody-run-fail");
    fs::path model = fs::path(main).parent_path();
    std::string record = (model.parent_path() / "record.txt").string();
    env.set("FAKE_ANYBODYCON_RECORD", record);
    env.set("FAKE_ANYBODYCON_H5", kH5);

    // --dry-run: nothing written (not even nStep), the command printed, nothing run.
    auto r = run({testutil::exe(), "anybody", "run", "--main", main, "--from", kPinch, "--dry-run", "--anybodycon",
                  kFake, "--nstep", "frames"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    CHECK(!fs::exists(record));
    CHECK(!fs::exists(model / "HAND Main.rosemotion.anymcr"));
    CHECK(!fs::exists(model / "Model/InterpolVec/Finger1.any"));
    CHECK(r.out.find("dry run: would write " + std::string(kPinch)) != std::string::npos);
    CHECK(r.out.find("dry run: would set " + main + ": nStep = 133") != std::string::npos);
    CHECK(r.out.find("dry run: would run in " + model.string()) != std::string::npos);
    CHECK(r.out.find(kFake + " -m 'HAND Main.rosemotion.anymcr' /deb 0 /ni") != std::string::npos);
    CHECK(read_file(main) == kMain);  // --nstep, but a dry run: MAIN untouched
    CHECK(!fs::exists(model / "Model"));

    // No AnyBodyCon anywhere: the files and the macro are written, exit 2, the macro named.
    {
        Env e2;
        std::string empty = testutil::scratch_dir("anybody-run-nocon");
        e2.set("PATH", empty);
        e2.set("HOME", empty);
        e2.unset("WINEPREFIX");
        e2.unset("ROSEMOTION_ANYBODYCON");
        r = run({testutil::exe(), "anybody", "run", "--main", main, "--from", kPinch});
    }
    CHECK(r.exit_code == 2);
    CHECK(fs::exists(model / "Model/InterpolVec/Finger1.any"));
    CHECK(r.err.find("no AnyBodyCon configured or found") != std::string::npos);
    CHECK(r.err.find((model / "HAND Main.rosemotion.anymcr").string()) != std::string::npos);

    // AnyBodyCon fails: exit 1 with its status; an ERROR in its log: exit 1 with the line.
    env.set("FAKE_ANYBODYCON_EXIT", "3");
    r = run({testutil::exe(), "anybody", "run", "--main", main, "--anybodycon", kFake});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("AnyBodyCon failed: exit status 3") != std::string::npos);
    env.unset("FAKE_ANYBODYCON_EXIT");
    env.set("FAKE_ANYBODYCON_ERROR", "1");
    r = run({testutil::exe(), "anybody", "run", "--main", main, "--anybodycon", kFake});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("AnyBodyCon reported 1 error(s)") != std::string::npos);
    CHECK(r.err.find("Kinematic analysis failed in time step 1") != std::string::npos);
    env.unset("FAKE_ANYBODYCON_ERROR");

    // Time-out: the child is stopped and gone, exit 1.
    env.set("FAKE_ANYBODYCON_SLEEP", "60");
    r = run({testutil::exe(), "anybody", "run", "--main", main, "--anybodycon", kFake, "--timeout", "1"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("did not finish within 1 s and was stopped") != std::string::npos);
    long pid = std::stol(read_record(record)["pid"][0]);
    CHECK(::kill(static_cast<pid_t>(pid), 0) != 0);
    env.unset("FAKE_ANYBODYCON_SLEEP");

    // No interpolation files at all: exit 2 before anything runs.
    fs::rename(model / "Model", model / "Model.away");
    r = run({testutil::exe(), "anybody", "run", "--main", main, "--anybodycon", kFake});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("has no interpolation files yet") != std::string::npos);
    // Only some of them: AnyBody cannot load the model ("Model loading skipped"), exit 1.
    fs::create_directories(model / "Model/InterpolVec");
    fs::copy_file(model / "Model.away/InterpolVec/TimeSeries.any", model / "Model/InterpolVec/TimeSeries.any");
    r = run({testutil::exe(), "anybody", "run", "--main", main, "--anybodycon", kFake});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("Model loading skipped") != std::string::npos);
    fs::remove_all(model / "Model");
    fs::rename(model / "Model.away", model / "Model");

    // Usage errors: exit 2, MAIN untouched.
    std::string before = read_file(main);
    r = run({testutil::exe(), "anybody", "run", "--main", main, "--ops", "load,dance", "--anybodycon", kFake});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("unknown operation \"dance\"") != std::string::npos);
    r = run({testutil::exe(), "anybody", "run", "--main", (model / "missing.any").string()});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("missing.any") != std::string::npos);
    std::string no_nstep = (model / "Plain.any").string();
    write_file_atomic(no_nstep, "Main = { AnyVar x = 1; };\n");
    r = run({testutil::exe(), "anybody", "run", "--main", no_nstep, "--from", kPinch, "--nstep", "10", "--dry-run"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("Plain.any: no `nStep = <number>;` to set") != std::string::npos);
    CHECK(read_file(no_nstep) == "Main = { AnyVar x = 1; };\n");
    r = run({testutil::exe(), "anybody", "run", "--main", main, "--from", kPinch, "--files", model.string()});
    CHECK(r.exit_code == 2);
    CHECK(read_file(main) == before);
}
