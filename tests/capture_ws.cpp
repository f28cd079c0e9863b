// The Leap WebSocket source against an independent server: the npm `ws`
// package under node (tests/js/leap_ws_server.mjs) streaming a corpus
// recording the way the native service or Ultraleap's bridge does. The take
// recorded from it must equal the recording read from the file.
#include "capture_support.hpp"
#include "test_util.hpp"

#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>

using namespace rosemotion;
namespace fs = std::filesystem;

namespace {

const std::string kPinchJson = testutil::data("corpus/leap/pinch-57fps.json");

std::string js_dir() { return std::string(ROSEMOTION_TEST_SOURCE) + "/js"; }

struct Server {
    pid_t pid = -1;
    int port = 0;
    std::string err_path;
    ~Server() {
        if (pid > 0) {
            kill(pid, SIGTERM);
            int st;
            waitpid(pid, &st, 0);
        }
    }
    // Exit status once the server has finished by itself (it exits when the
    // client disconnects after the last frame).
    int wait() {
        int st = 0;
        while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
        pid = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
};

// Starts node leap_ws_server.mjs and reads the port it listens on.
void start_server(Server& s, const std::vector<std::string>& extra, const std::string& dir) {
    const std::string missing = js_dir() + "/node_modules/ws is missing: run scripts/setup.sh (npm ci in tests/js)";
    REQUIRE_MESSAGE(fs::exists(js_dir() + "/node_modules/ws/package.json"), missing);
    int fds[2];
    REQUIRE(pipe(fds) == 0);
    s.err_path = dir + "/server.err";
    s.pid = fork();
    REQUIRE(s.pid >= 0);
    if (s.pid == 0) {
        dup2(fds[1], 1);
        int e = open(s.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(e, 2);
        close(fds[0]);
        std::vector<std::string> argv = {"node", js_dir() + "/leap_ws_server.mjs", kPinchJson};
        argv.insert(argv.end(), extra.begin(), extra.end());
        std::vector<char*> args;
        for (auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execvp(args[0], args.data());
        _exit(127);
    }
    close(fds[1]);
    std::string line;
    pollfd p{fds[0], POLLIN, 0};
    while (line.find('\n') == std::string::npos && ::poll(&p, 1, 20000) > 0) {
        char buf[256];
        ssize_t n = read(fds[0], buf, sizeof buf);
        if (n <= 0) break;
        line.append(buf, static_cast<std::size_t>(n));
    }
    close(fds[0]);
    const std::string why = "the node server did not start: " + read_file(s.err_path);
    REQUIRE_MESSAGE(line.find('\n') != std::string::npos, why);
    s.port = nlohmann::json::parse(line.substr(0, line.find('\n')))["port"].get<int>();
    REQUIRE(s.port > 0);
}

void check_equals_file(const Take& got) {
    testutil::require_same_records(got.frames, at_take_precision(read_leap_recording(kPinchJson)));
}

bool has_event(const TakeFileContents& c, const std::string& part) {
    for (auto& e : c.events)
        if (e.text.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("ws: a native-service stream records to the same take as the file") {
    std::string dir = testutil::scratch_dir("ws-native");
    Server s;
    start_server(s, {"--mode", "native"}, dir);
    const std::string url = "ws://127.0.0.1:" + std::to_string(s.port);
    auto r = testutil::run({testutil::exe(), "record", "--source", url, "--out", dir + "/w.take", "--frames", "133"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(s.wait() == 0);  // the server saw the whole stream go out and the client leave
    TakeFileContents c = read_take_file(dir + "/w.take");
    CHECK(c.recovery.closed);
    CHECK(c.metadata.source == url);
    check_equals_file(c.take);
    CHECK(has_event(c, "ws: connected to Leap service 2.3.1+33747, protocol v6"));
    CHECK(c.metadata.device.find("127.0.0.1") != std::string::npos);
}

TEST_CASE("ws: bridge quirks, a service restart and a v5-only service") {
    std::string dir = testutil::scratch_dir("ws-bridge");
    {
        Server s;
        start_server(s, {"--mode", "bridge", "--drop-after", "50"}, dir);
        const std::string url = "ws://127.0.0.1:" + std::to_string(s.port) + "/v6.json";
        auto r =
            testutil::run({testutil::exe(), "record", "--source", url, "--out", dir + "/b.take", "--frames", "133"});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(s.wait() == 0);
        CHECK(read_file(s.err_path).empty());  // the bridge accepted every client message as exact
        TakeFileContents c = read_take_file(dir + "/b.take");
        check_equals_file(c.take);
        CHECK(has_event(c, "ws: connected to Ultraleap WebSocket bridge, protocol v6"));
        CHECK(has_event(c, "ws: peripheral attached, streaming"));
        CHECK(has_event(c, "the Ultraleap bridge writes `undefined`"));
        CHECK(has_event(c, "ws: connection lost (close code 1001): reconnecting"));
        CHECK(has_event(c, "ws: 1 messages from the service were not valid frames"));
    }
    {
        Server s;
        start_server(s, {"--mode", "native", "--refuse-v6"}, dir);
        const std::string url = "ws://127.0.0.1:" + std::to_string(s.port);
        auto r =
            testutil::run({testutil::exe(), "record", "--source", url, "--out", dir + "/v5.take", "--frames", "133"});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        TakeFileContents c = read_take_file(dir + "/v5.take");
        check_equals_file(c.take);
        CHECK(has_event(c, "trying v5"));
        CHECK(has_event(c, "protocol v5"));
    }
}

TEST_CASE("ws: no service listening is reported, not fatal") {
    std::string dir = testutil::scratch_dir("ws-none");
    // A port nobody listens on: bind one, learn it, close it.
    int sock = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(bind(sock, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    socklen_t len = sizeof a;
    getsockname(sock, reinterpret_cast<sockaddr*>(&a), &len);
    const int port = ntohs(a.sin_port);
    close(sock);
    auto r = testutil::run({testutil::exe(), "record", "--source", "ws://127.0.0.1:" + std::to_string(port), "--out",
                            dir + "/n.take", "--duration", "0.5"});
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("cannot connect to ws://127.0.0.1:" + std::to_string(port)) != std::string::npos);
    TakeFileContents c = read_take_file(dir + "/n.take");
    CHECK(c.take.frames.empty());
    CHECK(c.end->stop_reason.find("duration reached") == 0);
}
