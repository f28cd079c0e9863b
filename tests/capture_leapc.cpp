// The LeapC source against stand-in libLeapC libraries built by the tests
// (tests/leapc_stub, one per layout family of docs/recording.md 4.2) that serve a
// recording through the LeapC ABI: every layout, connection and device
// events, BackgroundFrames policy, a service restart, left hands (LeapC's
// proper rotations vs the legacy convention), a missing library.
#include "test_util.hpp"

#include "capture/capture.hpp"
#include "capture/leapc.hpp"
#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "solve/solver.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <thread>

using namespace rosemotion;
using namespace rosemotion::capture;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");

std::string stub_dir(int v) { return std::string(ROSEMOTION_LEAPC_STUB_DIR) + "/leapc-v" + std::to_string(v); }

struct Env {
    explicit Env(const std::string& recording, const char* restart = nullptr) {
        setenv("ROSEMOTION_LEAPC_STUB_RECORDING", recording.c_str(), 1);
        if (restart)
            setenv("ROSEMOTION_LEAPC_STUB_RESTART_AFTER", restart, 1);
        else
            unsetenv("ROSEMOTION_LEAPC_STUB_RESTART_AFTER");
        unsetenv("ROSEMOTION_LEAPC_STUB_NO_SERVICE");
    }
    ~Env() {
        unsetenv("ROSEMOTION_LEAPC_STUB_RECORDING");
        unsetenv("ROSEMOTION_LEAPC_STUB_RESTART_AFTER");
        unsetenv("ROSEMOTION_LEAPC_STUB_NO_SERVICE");
    }
};

struct Captured {
    std::vector<Frame> frames;
    std::vector<std::string> events;
    CaptureStats stats;
};

// Runs the LeapC source on the capture thread until `frames` frames arrived
// (or 20 s passed, which fails the test).
Captured capture_leapc(const std::string& library, std::int64_t frames) {
    CaptureOptions co;
    co.max_frames = frames;
    Capture cap(make_leapc_source(library), co);
    cap.start();
    Captured out;
    CaptureRecord r;
    CaptureEvent e;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    for (;;) {
        bool done = cap.stats().finished;
        while (cap.pop(r)) {
            Frame f;
            f.id = r.header.id;
            f.timestamp_us = r.header.timestamp_us;
            f.host_time_us = r.header.host_time_us;
            for (int i = 0; i < r.header.hand_count; ++i) f.hands.push_back(decode_hand(r.hands[i]));
            out.frames.push_back(f);
        }
        while (cap.pop_event(e)) out.events.push_back(e.text);
        if (done) break;
        if (std::chrono::steady_clock::now() > deadline) {
            cap.request_stop("test deadline");
            cap.join();
            FAIL("the LeapC source did not deliver " << frames << " frames in 20 s");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    out.stats = cap.stats();
    return out;
}

// Same frames as the file: ids, timestamps, float positions exactly, bases
// to float precision, and the basis handedness of the legacy convention.
void check_same(const std::vector<Frame>& got, const Take& file) {
    REQUIRE(got.size() == file.frames.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        const Frame& a = got[i];
        const Frame& b = file.frames[i];
        REQUIRE(a.id == b.id);
        REQUIRE(a.timestamp_us == b.timestamp_us);
        REQUIRE(a.hands.size() == b.hands.size());
        for (std::size_t h = 0; h < a.hands.size(); ++h) {
            const Hand& x = a.hands[h];
            const Hand& y = b.hands[h];
            REQUIRE(x.type == y.type);
            REQUIRE(x.id == y.id);
            REQUIRE(x.palm.position == y.palm.position);
            REQUIRE(x.palm.normal == y.palm.normal);
            for (int f = 0; f < 5; ++f)
                for (int k = 0; k < 4; ++k) {
                    REQUIRE(x.digits[f].bones[k].prev_joint == y.digits[f].bones[k].prev_joint);
                    REQUIRE(x.digits[f].bones[k].next_joint == y.digits[f].bones[k].next_joint);
                    const Mat3& p = x.digits[f].bones[k].basis;
                    const Mat3& q = y.digits[f].bones[k].basis;
                    REQUIRE(determinant(p) * determinant(q) > 0);
                    for (int r = 0; r < 3; ++r)
                        for (int c = 0; c < 3; ++c) REQUIRE(std::fabs(p[r][c] - q[r][c]) < 2e-6);
                }
            REQUIRE(x.arm.wrist == y.arm.wrist);
        }
    }
}

bool has(const std::vector<std::string>& events, const std::string& part) {
    for (auto& e : events)
        if (e.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("leapc: every layout family serves the recording through the ABI") {
    Env env(kPinch);
    const Take file = at_take_precision(read_leap_recording(kPinch));
    for (int v : {3, 4, 5}) {
        CAPTURE(v);
        LeapCLibraryInfo info = find_leapc_library(stub_dir(v));
        REQUIRE(info.found);
        CHECK(info.layout == (v == 3 ? "3.x" : v == 4 ? "4.x-5.1" : "5.2+"));
        Captured c = capture_leapc(stub_dir(v), 133);
        check_same(c.frames, file);
        CHECK(c.stats.frames_dropped == 0);
        CHECK(has(c.events, "LeapC: loaded " + stub_dir(v)));
        CHECK(has(c.events, "LeapC: connected to the tracking service"));
        CHECK(has(c.events, "LeapC: device attached: Leap Motion Controller 2, serial STUB-0042"));
        if (v == 5) CHECK(has(c.events, "(client 5.13.1, service 5.13.2)"));
    }
}

TEST_CASE("leapc: a service restart is survived, the policy set again") {
    Env env(kPinch, "50");
    Captured c = capture_leapc(stub_dir(5), 133);
    // The stub sends no frames until BackgroundFrames is set on the new
    // connection: all 133 arriving shows the source re-set it.
    check_same(c.frames, at_take_precision(read_leap_recording(kPinch)));
    CHECK(has(c.events, "connection to the tracking service lost"));
    int connected = 0;
    for (auto& e : c.events) connected += e.find("LeapC: connected") != std::string::npos;
    CHECK(connected == 2);
}

TEST_CASE("leapc: left and right hands through LeapC's proper rotations, via rosemotion record") {
    std::string dir = testutil::scratch_dir("leapc-record");
    // Two synthetic hands make the stub's recording: left bases are mirrored
    // (det -1) in the take, proper rotations in LeapC.
    auto r = testutil::run({testutil::exe(), "record", "--source", "synthetic:thumb", "--frames", "200", "--out",
                            dir + "/two.take", "--as-fast-as-possible", "--quiet"});
    REQUIRE(r.exit_code == 0);
    Env env(dir + "/two.take");
    r = testutil::run({testutil::exe(), "record", "--source", "leapc", "--leapc-library", stub_dir(5), "--frames",
                       "200", "--out", dir + "/l.take"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    TakeFileContents got = read_take_file(dir + "/l.take");
    Take file = read_take_file(dir + "/two.take").take;
    check_same(got.take.frames, file);
    CHECK(got.metadata.source == "leapc");
    CHECK(got.metadata.device.find("LeapC") == 0);
    REQUIRE(got.end.has_value());
    CHECK(got.end->device == "LeapC client 5.13.1, service 5.13.2, Leap Motion Controller 2, serial STUB-0042");
    CHECK(got.take.info.device.find("serial STUB-0042") != std::string::npos);
    // Angles of both hands survive the trip to 0.01 deg.
    for (HandType side : {HandType::Left, HandType::Right}) {
        SolveOptions o;
        o.hand = side;
        SolveResult a = solve(file, o), b = solve(got.take, o);
        REQUIRE(a.frames() == b.frames());
        double worst = 0;
        for (std::size_t i = 0; i < a.angles_deg.size(); ++i)
            worst = std::max(worst, std::fabs(a.angles_deg[i] - b.angles_deg[i]));
        CHECK(worst < 0.01);
    }
}

TEST_CASE("leapc: no library, no service") {
    std::string dir = testutil::scratch_dir("leapc-missing");
    auto r = testutil::run({testutil::exe(), "record", "--source", "leapc", "--leapc-library", dir + "/nowhere.so",
                            "--out", dir + "/x.take", "--frames", "1"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("no LeapC library found (tried: " + dir + "/nowhere.so)") != std::string::npos);
    CHECK(r.err.find("--leapc-library") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir + "/x.take"));
    // A library that is not LeapC.
    r = testutil::run({testutil::exe(), "record", "--source", "leapc", "--leapc-library", "libz.so.1", "--out",
                       dir + "/x.take", "--frames", "1"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("not a LeapC library") != std::string::npos);
    // The library is there but the service never answers: not fatal.
    Env env(kPinch);
    setenv("ROSEMOTION_LEAPC_STUB_NO_SERVICE", "1", 1);
    r = testutil::run({testutil::exe(), "record", "--source", "leapc", "--leapc-library", stub_dir(4), "--out",
                       dir + "/n.take", "--duration", "0.3"});
    CHECK(r.exit_code == 0);
    TakeFileContents c = read_take_file(dir + "/n.take");
    CHECK(c.take.frames.empty());
    CHECK(c.end->stop_reason.find("duration reached") == 0);
}
