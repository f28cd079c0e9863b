// The recorder under stress: several reader threads hammer the latest frame,
// the statistics and the event history while the synthetic source runs in
// real time at 1 kHz and 10 kHz and takes are started and stopped several
// times while it streams. Readers always see whole frames (the synthetic
// frame's id, index and timestamp agree, its hands are byte for byte those
// of frame id-1), never go back in time, and cause no drops; every take is
// complete and holds exactly the frames the recorder says it recorded, equal
// to the synthetic frames. Written to be race-free for ThreadSanitizer.
#include "test_util.hpp"

#include "capture/recorder.hpp"
#include "capture/synthetic.hpp"
#include "formats/take/take_file.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <thread>

using namespace rosemotion;
using namespace rosemotion::capture;
namespace fs = std::filesystem;

namespace {

// The records the capture thread makes of synthetic frame k (id k + 1).
struct Expected {
    explicit Expected(const SyntheticOptions& o) : src(o) {}
    TakeFrameRecord header(std::int64_t id) const { return encode_frame_header(src.frame(id - 1)); }
    bool same_hands(const CaptureRecord& r) const {
        Frame f = src.frame(r.header.id - 1);
        if (static_cast<int>(f.hands.size()) != r.header.hand_count) return false;
        for (int i = 0; i < r.header.hand_count; ++i) {
            TakeHandRecord h;
            encode_hand(f.hands[static_cast<std::size_t>(i)], h);
            if (std::memcmp(&h, &r.hands[i], sizeof h) != 0) return false;
        }
        return true;
    }
    SyntheticSource src;
};

struct ReaderResult {
    std::int64_t reads = 0, full_checks = 0, torn = 0, backwards = 0, stats_backwards = 0, new_frames = 0;
    std::int64_t events = 0, events_missed = 0, events_out_of_order = 0;
};

// One reader: latest frame, statistics and events as fast as it can until `done`.
void reader(const Recorder& rec, const Expected& ex, double rate_hz, const std::atomic<bool>& done, ReaderResult& out) {
    CaptureRecord r;
    std::int64_t last_id = 0, last_from_source = 0, last_recorded = 0;
    std::uint64_t cursor = 0, last_seq = 0;
    while (!done.load(std::memory_order_acquire)) {
        if (rec.latest(r)) {
            ++out.reads;
            const std::int64_t id = r.header.id;
            const bool header_ok = r.source_index == id && r.header.hand_count == 1 &&
                                   r.header.timestamp_us == std::llround(static_cast<double>(id - 1) * 1e6 / rate_hz);
            bool ok = header_ok;
            // The full comparison (a synthesis) on every new frame; the other reads check the header.
            if (ok && id != last_id) {
                ++out.full_checks;
                ok = ex.same_hands(r);
            }
            if (!ok) ++out.torn;
            if (id < last_id) ++out.backwards;
            if (id != last_id) ++out.new_frames;
            last_id = id;
        }
        const RecorderStats s = rec.stats();
        if (s.capture.frames_from_source < last_from_source || s.frames_recorded < last_recorded) ++out.stats_backwards;
        last_from_source = s.capture.frames_from_source;
        last_recorded = s.frames_recorded;
        std::uint64_t missed = 0;
        for (const RecorderEvent& e : rec.events_since(cursor, &missed)) {
            ++out.events;
            if (e.sequence <= last_seq) ++out.events_out_of_order;
            last_seq = e.sequence;
        }
        out.events_missed += static_cast<std::int64_t>(missed);
    }
}

// Waits (bounded) for an event of `kind` about recording `number`.
bool wait_for(const Recorder& rec, std::uint64_t& cursor, RecorderEventKind kind, std::uint64_t number,
              std::string* text = nullptr) {
    for (int i = 0; i < 2000; ++i) {
        for (const RecorderEvent& e : rec.events_since(cursor))
            if (e.kind == kind && e.recording == number) {
                if (text) *text = e.text;
                return true;
            }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
}

void stress(double rate_hz, int readers, int takes) {
    SyntheticOptions o;
    o.rate_hz = rate_hz;
    o.realtime = true;
    o.seed = 5;
    const Expected ex(o);
    RecorderOptions ro;
    ro.hand = HandChoice::Right;
    ro.ring_capacity = 1 << 15;  // 3 s at 10 kHz: only a stalled machine could drop
    Recorder rec(std::make_unique<SyntheticSource>(o), ro);
    std::atomic<bool> done{false};
    std::vector<ReaderResult> results(static_cast<std::size_t>(readers));
    std::vector<std::thread> threads;
    for (int i = 0; i < readers; ++i)
        threads.emplace_back([&, i] { reader(rec, ex, rate_hz, done, results[static_cast<std::size_t>(i)]); });

    const std::string dir = testutil::scratch_dir("recorder-stress-" + std::to_string(static_cast<int>(rate_hz)));
    rec.start();
    std::uint64_t cursor = 0;
    std::vector<std::string> paths;
    std::vector<std::uint64_t> numbers;
    for (int k = 0; k < takes; ++k) {
        std::this_thread::sleep_for(std::chrono::milliseconds(150));  // live view only
        RecordingRequest rq;
        rq.path = dir + "/take" + std::to_string(k) + ".take";
        fs::remove(rq.path);
        const std::uint64_t n = rec.start_recording(rq);
        REQUIRE(wait_for(rec, cursor, RecorderEventKind::RecordingStarted, n));
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
        rec.stop_recording("take " + std::to_string(k) + " done");
        std::string reason;
        REQUIRE(wait_for(rec, cursor, RecorderEventKind::RecordingStopped, n, &reason));
        CHECK(reason == "take " + std::to_string(k) + " done");
        paths.push_back(rq.path);
        numbers.push_back(n);
    }
    // After the last take the live view goes on.
    CaptureRecord before, after;
    REQUIRE(rec.latest(before));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    REQUIRE(rec.latest(after));
    CHECK(after.header.id > before.header.id);
    CHECK_FALSE(rec.stats().recording);
    rec.stop();
    rec.join();
    done.store(true, std::memory_order_release);
    for (auto& t : threads) t.join();

    const RecorderStats st = rec.stats();
    CHECK(st.finished);
    CHECK(st.capture.frames_dropped == 0);
    CHECK(st.capture.frames_from_source == st.capture.frames_queued);
    CHECK(st.frames_drained == st.capture.frames_queued);
    MESSAGE(rate_hz << " Hz, " << readers << " readers: " << st.capture.frames_from_source
                    << " frames from the source, " << st.frames_recorded << " recorded in " << takes
                    << " takes, capture work p99 " << rec.capture_work().percentile_ns(0.99) * 1e-3
                    << " us, ring latency p99 " << rec.ring_latency().percentile_ns(0.99) * 1e-6 << " ms");
    for (int i = 0; i < readers; ++i) {
        const ReaderResult& r = results[static_cast<std::size_t>(i)];
        CAPTURE(i);
        CHECK(r.reads > 100);
        CHECK(r.full_checks > 10);
        CHECK(r.new_frames > 10);
        CHECK(r.torn == 0);
        CHECK(r.backwards == 0);
        CHECK(r.stats_backwards == 0);
        CHECK(r.events > 0);
        CHECK(r.events_missed == 0);
        CHECK(r.events_out_of_order == 0);
        MESSAGE("reader " << i << ": " << r.reads << " reads, " << r.new_frames << " new frames seen, " << r.full_checks
                          << " compared byte for byte");
    }

    // Every take: complete, exactly the frames recorded, contiguous, equal to the synthetic frames.
    const std::vector<RecordingSummary> sums = rec.recordings();
    REQUIRE(sums.size() == static_cast<std::size_t>(takes));
    std::int64_t previous_last = 0, total = 0;
    for (int k = 0; k < takes; ++k) {
        CAPTURE(k);
        const RecordingSummary& s = sums[static_cast<std::size_t>(k)];
        CHECK(s.number == numbers[static_cast<std::size_t>(k)]);
        CHECK(s.started);
        CHECK(s.error.empty());
        CHECK(s.frames_dropped == 0);
        TakeFileContents c = read_take_file(paths[static_cast<std::size_t>(k)]);
        CHECK(c.recovery.closed);
        CHECK(c.recovery.problems.empty());
        REQUIRE(c.end.has_value());
        CHECK(c.end->stop_reason == "take " + std::to_string(k) + " done");
        REQUIRE(static_cast<std::int64_t>(c.take.frames.size()) == s.frames_recorded);
        CHECK(c.end->frames_recorded == s.frames_recorded);
        CHECK(c.end->frames_dropped == 0);
        CHECK(s.bytes == static_cast<std::int64_t>(fs::file_size(paths[static_cast<std::size_t>(k)])));
        // 250 ms of frames (fewer when the machine cannot synthesise 10 kHz, e.g. under ThreadSanitizer).
        CHECK(s.frames_recorded >= 10);
        REQUIRE(!c.take.frames.empty());
        CHECK(c.take.frames.front().id > previous_last);  // takes do not overlap
        CHECK(s.frames_from_source == c.take.frames.back().id - c.take.frames.front().id + 1);
        for (std::size_t i = 0; i < c.take.frames.size(); ++i) {
            const Frame& f = c.take.frames[i];
            REQUIRE(f.id == c.take.frames.front().id + static_cast<std::int64_t>(i));
            const Frame truth = at_take_precision(ex.src.frame(f.id - 1));
            REQUIRE(f.timestamp_us == truth.timestamp_us);
            REQUIRE(f.hands.size() == 1);
            TakeHandRecord a, b;
            encode_hand(f.hands[0], a);
            encode_hand(truth.hands[0], b);
            REQUIRE(std::memcmp(&a, &b, sizeof a) == 0);
        }
        previous_last = c.take.frames.back().id;
        total += s.frames_recorded;
    }
    CHECK(st.frames_recorded == total);
}

}  // namespace

TEST_CASE("recorder: 4 readers hammer the live view at 1 kHz while 3 takes are recorded") { stress(1000, 4, 3); }

TEST_CASE("recorder: 3 readers hammer the live view at 10 kHz while 4 takes are recorded") { stress(10000, 3, 4); }

TEST_CASE("recorder: the take starts at the first frame when asked before start(), limits, refusals") {
    const std::string dir = testutil::scratch_dir("recorder-limits");
    SyntheticOptions o;
    o.realtime = false;
    o.frames = 1000;
    RecorderOptions ro;
    ro.block_when_full = true;
    {
        fs::remove(dir + "/a.take");
        SyntheticOptions endless = o;
        endless.frames = 0;
        Recorder rec(std::make_unique<SyntheticSource>(endless), ro);
        RecordingRequest rq;
        rq.path = dir + "/a.take";
        rq.max_frames = 250;
        const std::uint64_t n = rec.start_recording(rq);
        CHECK(n == 1);
        rec.start();
        std::uint64_t cursor = 0;
        REQUIRE(wait_for(rec, cursor, RecorderEventKind::RecordingStopped, 1));
        // A second request while none is open works; one with the same path is refused.
        RecordingRequest again = rq;
        const std::uint64_t m = rec.start_recording(again);
        std::string why;
        REQUIRE(wait_for(rec, cursor, RecorderEventKind::RecordingFailed, m, &why));
        CHECK(why.find("already exists") != std::string::npos);
        rec.stop();
        rec.join();
        const auto sums = rec.recordings();
        REQUIRE(sums.size() == 2);
        CHECK(sums[0].stop_reason == "frame count reached");
        CHECK(sums[0].frames_recorded == 250);
        CHECK_FALSE(sums[1].started);
        Take t = read_take_file(dir + "/a.take").take;
        REQUIRE(t.frames.size() == 250);
        CHECK(t.frames.front().id == 1);
        CHECK(t.frames.back().id == 250);
    }
    {
        fs::remove(dir + "/b.take");
        Recorder rec(std::make_unique<SyntheticSource>(o), ro);
        RecordingRequest rq;
        rq.path = dir + "/b.take";
        rq.max_take_time_s = 1.5;
        const std::uint64_t first = rec.start_recording(rq);
        // A second one while the first is pending: refused.
        RecordingRequest other;
        other.path = dir + "/c.take";
        const std::uint64_t m = rec.start_recording(other);
        rec.start();
        std::uint64_t cursor = 0;
        std::string why;
        REQUIRE(wait_for(rec, cursor, RecorderEventKind::RecordingFailed, m, &why));
        CHECK(why.find("a recording is already") == 0);
        rec.join();
        CHECK_FALSE(fs::exists(dir + "/c.take"));
        const auto sums = rec.recordings();
        REQUIRE(sums.size() == 2);
        CHECK(sums[0].number == m);  // refused first
        const RecordingSummary& s = sums[1];
        CHECK(s.number == first);
        CHECK(s.stop_reason == "duration reached");
        CHECK(s.frames_recorded == 181);  // 0 .. 1.5 s at 120 Hz
        CHECK(read_take_file(dir + "/b.take").end->frames_recorded == 181);
    }
    {
        // The source ends while a take is open: it closes with "source ended", complete.
        fs::remove(dir + "/d.take");
        Recorder rec(std::make_unique<SyntheticSource>(o), ro);
        RecordingRequest rq;
        rq.path = dir + "/d.take";
        rec.start_recording(rq);
        rec.start();
        rec.join();
        TakeFileContents c = read_take_file(dir + "/d.take");
        CHECK(c.recovery.closed);
        CHECK(c.end->stop_reason == "source ended");
        CHECK(c.take.frames.size() == 1000);
        CHECK(c.end->frames_from_source == 1000);
        // After the end a request fails at once.
        std::uint64_t cursor = 0;
        const std::uint64_t n = rec.start_recording(rq);
        std::string why;
        REQUIRE(wait_for(rec, cursor, RecorderEventKind::RecordingFailed, n, &why));
        CHECK(why == "the recorder has stopped");
    }
}
