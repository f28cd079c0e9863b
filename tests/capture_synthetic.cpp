// The synthetic hand: its known joint angles are what the solver recovers
// (to 0.01 degrees, in memory and through the take format), its frames obey
// the Leap invariants, it is deterministic for a seed; and the capture thread
// around it: ring drops counted, events in order, a start that does not wait
// for the source, the docs/recording.md 6.3 frame-rate rule in the recorder,
// tracker states.
#include "test_util.hpp"

#include "capture/capture.hpp"
#include "capture/recorder.hpp"
#include "capture/synthetic.hpp"
#include "formats/take/take_file.hpp"
#include "solve/solver.hpp"
#include "util/error.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

using namespace rosemotion;
using namespace rosemotion::capture;

namespace {

Take synthetic_take(SyntheticOptions o) {
    o.realtime = false;
    SyntheticSource src(o);
    src.open();
    Take t;
    t.info.source = src.name();
    Frame f;
    while (src.poll(f, 10) == PollStatus::Frame) t.frames.push_back(f);
    return t;
}

// Largest |solver - truth| over every frame and joint, and the largest |truth|.
std::pair<double, double> truth_error(const Take& take, const SyntheticHand& hand, HandType side) {
    SolveOptions opt;
    opt.reference = ReferenceMode::FirstFrame;
    opt.hand = side;
    SolveResult r = solve(take, opt);
    REQUIRE(r.frames() == static_cast<int>(take.frames.size()));
    double worst = 0, biggest = 0;
    for (int f = 0; f < r.frames(); ++f) {
        NodeAngles truth =
            hand.angles(static_cast<double>(take.frames[static_cast<std::size_t>(f)].timestamp_us) * 1e-6);
        for (int n = 0; n < kHandNodes; ++n) {
            const double* a = r.angles(f, n);
            for (int k = 0; k < 3; ++k) {
                worst = std::max(worst, std::fabs(a[k] - truth[n][k]));
                biggest = std::max(biggest, std::fabs(truth[n][k]));
            }
        }
    }
    return {worst, biggest};
}

}  // namespace

TEST_CASE("synthetic: the solver recovers the known joint angles to 0.01 deg") {
    for (SyntheticMotion m :
         {SyntheticMotion::Mix, SyntheticMotion::OpenToFist, SyntheticMotion::FingerTaps, SyntheticMotion::WristFlexion,
          SyntheticMotion::Pronation, SyntheticMotion::ThumbOpposition}) {
        for (HandType side : {HandType::Right, HandType::Left}) {
            const std::string what = std::string(to_string(m)) + " " + to_string(side);
            CAPTURE(what);
            SyntheticOptions o;
            o.motion = m;
            o.hand = side;
            o.rate_hz = 120;
            o.seed = 7;
            o.frames = m == SyntheticMotion::Mix ? 1400 : 400;  // one whole cycle
            Take take = synthetic_take(o);
            SyntheticHand hand(m, 7);
            auto [exact, biggest] = truth_error(take, hand, side);
            // A real motion (tens of degrees), recovered to rounding error.
            CHECK(biggest > 20);
            CHECK(exact < 1e-9);
            // Through the take format (float32, quaternions): still far
            // below 0.01 deg.
            auto [stored, biggest2] = truth_error(at_take_precision(take), hand, side);
            CHECK(stored < 0.01);
            MESSAGE(what << ": largest |angle| " << biggest << " deg, error " << exact << " deg in memory, " << stored
                         << " deg through a take");
        }
    }
}

TEST_CASE("synthetic: both hands, each with its own exact angles") {
    SyntheticOptions o;
    o.motion = SyntheticMotion::OpenToFist;
    o.both_hands = true;
    o.frames = 240;
    Take take = synthetic_take(o);
    for (auto& f : take.frames) REQUIRE(f.hands.size() == 2);
    SyntheticHand hand(o.motion, o.seed);
    CHECK(truth_error(take, hand, HandType::Right).first < 1e-9);
    CHECK(truth_error(take, hand, HandType::Left).first < 1e-9);
    // Mirror images 220 mm apart.
    const Frame& f = take.frames[100];
    CHECK(f.hands[0].palm.position.x == doctest::Approx(-f.hands[1].palm.position.x));
    CHECK(f.hands[0].palm.position.x - f.hands[1].palm.position.x > 150);
}

TEST_CASE("synthetic: frames obey the Leap invariants (docs/skeleton.md 8)") {
    SyntheticOptions o;
    o.frames = 1332;  // the whole mix
    o.both_hands = true;
    Take take = synthetic_take(o);
    for (const Frame& f : take.frames)
        for (const Hand& h : f.hands) {
            REQUIRE(norm(h.palm.normal) == doctest::Approx(1));
            REQUIRE(norm(h.palm.direction) == doctest::Approx(1));
            REQUIRE(std::fabs(dot(h.palm.normal, h.palm.direction)) < 1e-9);
            const double sign = h.type == HandType::Left ? -1 : 1;
            REQUIRE(determinant(h.arm.basis) == doctest::Approx(sign));
            REQUIRE(dot(h.arm.basis.col(2), normalized(h.arm.elbow - h.arm.wrist)) == doctest::Approx(1));
            REQUIRE(h.digits[0].bones[0].prev_joint == h.digits[0].bones[0].next_joint);
            for (int d = 0; d < 5; ++d)
                for (int b = d == 0 ? 1 : 0; b < 4; ++b) {
                    const Bone& bone = h.digits[d].bones[b];
                    REQUIRE(determinant(bone.basis) == doctest::Approx(sign));
                    Mat3 btb = transpose(bone.basis) * bone.basis;
                    for (int r = 0; r < 3; ++r)
                        for (int c = 0; c < 3; ++c) REQUIRE(btb[r][c] == doctest::Approx(r == c ? 1.0 : 0.0));
                    REQUIRE(dot(bone.basis.col(2), normalized(bone.next_joint - bone.prev_joint)) ==
                            doctest::Approx(-1));
                    if (b < 3) REQUIRE(bone.next_joint == h.digits[d].bones[b + 1].prev_joint);
                }
            // Chirality check of docs/skeleton.md 8 on the right-hand form.
            Vec3 n = h.palm.normal, dir = h.palm.direction;
            Vec3 across = h.digits[4].bones[1].prev_joint - h.digits[1].bones[1].prev_joint;
            REQUIRE(dot(cross(n, dir), across) * sign > 0);
            // Above the device, within its range.
            REQUIRE(h.palm.position.y > 80);
            REQUIRE(h.palm.position.y < 400);
        }
}

TEST_CASE("synthetic: deterministic for a seed, different across seeds") {
    SyntheticOptions o;
    o.frames = 300;
    Take a = synthetic_take(o), b = synthetic_take(o);
    o.seed = 2;
    Take c = synthetic_take(o);
    REQUIRE(a.frames.size() == 300);
    bool all_same = true, any_diff = false;
    for (std::size_t i = 0; i < a.frames.size(); ++i) {
        all_same =
            all_same &&
            a.frames[i].hands[0].digits[2].bones[3].next_joint == b.frames[i].hands[0].digits[2].bones[3].next_joint &&
            a.frames[i].timestamp_us == b.frames[i].timestamp_us;
        any_diff = any_diff || !(a.frames[i].hands[0].digits[2].bones[3].next_joint ==
                                 c.frames[i].hands[0].digits[2].bones[3].next_joint);
    }
    CHECK(all_same);
    CHECK(any_diff);
    // First frame at rest, timestamps exact multiples of the period.
    CHECK(a.frames[0].timestamp_us == 0);
    CHECK(a.frames[120].timestamp_us == 1000000);
    CHECK(a.frames[1].timestamp_us == 8333);
    SyntheticHand hand(SyntheticMotion::Mix, 1);
    for (auto& v : hand.angles(0)) CHECK(norm(v) == 0);
}

TEST_CASE("capture: a full ring drops frames and counts every one, events in order") {
    SyntheticOptions o;
    o.realtime = false;
    o.frames = 100;
    CaptureOptions co;
    co.ring_capacity = 8;
    Capture cap(std::make_unique<SyntheticSource>(o), co);
    CHECK(cap.stats().state == CaptureState::NotStarted);
    cap.start();
    cap.join();  // the source ends by itself; nobody consumed meanwhile
    CaptureStats s = cap.stats();
    CHECK(s.finished);
    CHECK(s.state == CaptureState::Stopped);
    CHECK(s.stop_reason == "source ended");
    CHECK(s.frames_from_source == 100);
    CHECK(s.frames_queued == 8);
    CHECK(s.frames_dropped == 92);
    CHECK(s.frames_from_source == s.frames_queued + s.frames_dropped);
    CaptureRecord r;
    std::vector<std::int64_t> ids, drops_before;
    while (cap.pop(r)) {
        ids.push_back(r.header.id);
        drops_before.push_back(r.drops_before);
        CHECK(r.source_index == r.header.id);
    }
    CHECK(ids == std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8});
    CHECK(drops_before == std::vector<std::int64_t>(8, 0));
    // The newest frame is published whether or not it found room in the ring.
    REQUIRE(cap.latest(r));
    CHECK(r.header.id == 100);
    CHECK(r.drops_before == 91);
    CaptureEvent e;
    std::vector<std::string> events;
    while (cap.pop_event(e)) events.push_back(std::string(to_string(e.kind)) + ": " + e.text);
    REQUIRE(events.size() == 4);
    CHECK(events[0] == "opening: synthetic:mix");
    CHECK(events[1].find("open: synthetic right hand, 120 Hz, seed 1") == 0);
    CHECK(events[2] == "tracker: tracker: tracking");
    CHECK(events[3] == "stopped: source ended");
}

TEST_CASE("capture: start() does not wait for the source, an open() error is an event") {
    // A source whose open() takes 300 ms and then fails with bad input.
    struct SlowBad : FrameSource {
        std::string name() const override { return "slow-bad"; }
        void open() override {
            std::this_thread::sleep_for(std::chrono::milliseconds(300));
            throw InputError("bad.json", "not a recording", 1, 2);
        }
        PollStatus poll(Frame&, int) override { return PollStatus::Ended; }
    };
    Capture cap(std::make_unique<SlowBad>(), {});
    const auto t0 = std::chrono::steady_clock::now();
    cap.start();
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(took < 0.2);
    CHECK(cap.stats().state == CaptureState::Opening);
    cap.join();
    CaptureStats s = cap.stats();
    CHECK(s.state == CaptureState::Failed);
    CHECK(s.failed);
    CHECK(s.stop_reason == "source failed: bad.json:1:2: not a recording");
    CaptureEvent e;
    std::vector<CaptureEvent> events;
    while (cap.pop_event(e)) events.push_back(e);
    REQUIRE(events.size() == 3);
    CHECK(events[0].kind == CaptureEventKind::Opening);
    CHECK(events[1].kind == CaptureEventKind::Error);
    CHECK(events[1].bad_input);
    CHECK(std::string(events[1].text) == "bad.json:1:2: not a recording");
    CHECK(events[2].kind == CaptureEventKind::Stopped);
}

TEST_CASE("capture: the rate shown is the source's by its timestamps, also when frames arrive in bursts") {
    // A 100 Hz source whose frames arrive 30 at a time every 300 ms, as from
    // a capture thread that was held up and catches up. By arrival a half
    // second window holds 31 frames in 0.6 s or 61 in 0.9 s: 52 or 68 Hz.
    struct Bursty : FrameSource {
        SyntheticSource synth{[] {
            SyntheticOptions o;
            o.realtime = false;
            o.rate_hz = 100;
            return o;
        }()};
        int next = 0;
        std::string name() const override { return "bursty"; }
        PollStatus poll(Frame& out, int) override {
            if (next >= 150) return PollStatus::Ended;
            if (next % 30 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));
            out = synth.frame(next++);
            return PollStatus::Frame;
        }
    };
    Capture cap(std::make_unique<Bursty>(), {});
    cap.start();
    cap.join();
    CaptureStats s = cap.stats();
    CHECK(s.frames_from_source == 150);
    CHECK(s.rate_hz == doctest::Approx(100).epsilon(1e-9));
}

TEST_CASE("recorder: frame-rate setting and hand choice follow docs/recording.md 6") {
    SyntheticOptions o;
    o.realtime = false;
    o.frames = 600;
    o.both_hands = true;
    RecorderOptions ro;
    ro.fps = 50;
    ro.hand = HandChoice::Left;
    ro.block_when_full = true;
    const std::string path = testutil::scratch_dir("recorder-fps") + "/fps.take";
    std::filesystem::remove(path);
    Recorder rec(std::make_unique<SyntheticSource>(o), ro);
    RecordingRequest rq;
    rq.path = path;
    rec.start_recording(rq);
    rec.start();
    rec.join();
    auto sum = rec.last_recording();
    REQUIRE(sum);
    CHECK(sum->error == "");
    CHECK(sum->stop_reason == "source ended");
    TakeFileContents c = read_take_file(path);
    CHECK(c.recovery.closed);
    CHECK(c.metadata.hand == "left");
    CHECK(c.metadata.fps_setting == 50);
    const std::vector<Frame>& got = c.take.frames;
    CHECK(rec.stats().capture.frames_dropped == 0);
    CHECK(sum->frames_recorded == static_cast<std::int64_t>(got.size()));
    CHECK(c.end->frames_recorded == static_cast<std::int64_t>(got.size()));
    // The solver's own throttle on the unfiltered frames picks the same ones.
    SolveOptions so;
    so.fps = 50;
    so.hand = HandType::Left;
    Take all = synthetic_take(o);
    HandTrack track = extract_hand_track(all, so);
    REQUIRE(got.size() == static_cast<std::size_t>(track.frames()));
    for (std::size_t i = 0; i < got.size(); ++i) {
        CHECK(got[i].timestamp_us == track.timestamps_us[i]);
        REQUIRE(got[i].hands.size() == 1);
        CHECK(got[i].hands[0].type == HandType::Left);
    }
    CHECK(got[1].timestamp_us - got[0].timestamp_us == 25000);  // 120 Hz, > 20 000 us apart
    // From the take's first to its last frame the source delivered every frame in between.
    CHECK(sum->frames_from_source == got.back().id - got.front().id + 1);
}

TEST_CASE("capture: tracker states") {
    SyntheticOptions o;
    o.both_hands = true;
    SyntheticSource src(o);
    Frame both = src.frame(10);
    Frame none = both;
    none.hands.clear();
    Frame left = both;
    left.hands.erase(left.hands.begin());
    Frame right = both;
    right.hands.pop_back();
    Frame fingerless = right;
    fingerless.hands[0].has_fingers = false;
    CHECK(tracker_state(none, HandChoice::Right) == TrackerState::NoHand);
    CHECK(tracker_state(left, HandChoice::Right) == TrackerState::LeftHandOnly);
    CHECK(tracker_state(right, HandChoice::Left) == TrackerState::RightHandOnly);
    CHECK(tracker_state(fingerless, HandChoice::Right) == TrackerState::NoFingers);
    CHECK(tracker_state(fingerless, HandChoice::Both) == TrackerState::NoFingers);
    CHECK(tracker_state(right, HandChoice::Right) == TrackerState::Tracking);
    CHECK(tracker_state(both, HandChoice::Both) == TrackerState::Tracking);
    CHECK(std::string(to_string(TrackerState::LeftHandOnly)) == "left hand only");
}
