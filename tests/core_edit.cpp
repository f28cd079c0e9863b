// The editable take: clips over source frames, every edit command with its
// undo and redo, merging of drags, the history's byte budget, split, markers
// across cuts. Timelines are the timestamps of a real recording of the corpus.
#include "test_util.hpp"

#include "edit/session.hpp"
#include "formats/take/take_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <random>

using namespace rosemotion;

namespace {

std::shared_ptr<const FrameTimeline> recording_timeline() {
    static auto tl = [] {
        Take t = read_take_or_recording(testutil::data("corpus/leap/grab.json.lz"));
        std::vector<std::int64_t> ts;
        for (const Frame& f : t.frames) ts.push_back(f.timestamp_us);
        return std::make_shared<const TimestampTimeline>(std::move(ts));
    }();
    return tl;
}

/// Brute-force check of a clip's mappings against its expanded frame list.
void check_mapping(const Clip& c) {
    std::vector<int> frames = c.source_frames();
    REQUIRE(static_cast<int>(frames.size()) == c.frames());
    for (int p = 0; p < c.frames(); ++p) {
        REQUIRE(c.source_frame(p) == frames[static_cast<std::size_t>(p)]);
        REQUIRE(c.position_of(frames[static_cast<std::size_t>(p)]) == p);
    }
    // Frames not in the clip map to -1.
    int last = frames.back();
    std::vector<char> in(static_cast<std::size_t>(last + 2), 0);
    for (int f : frames) in[static_cast<std::size_t>(f)] = 1;
    for (int f = 0; f <= last + 1; ++f)
        if (!in[static_cast<std::size_t>(f)]) REQUIRE(c.position_of(f) == -1);
}

/// A fake clock the merge window reads.
struct FakeClock {
    double t = 0;
    SessionOptions options(std::size_t budget = History::kDefaultBudgetBytes) {
        SessionOptions o;
        o.history_budget_bytes = budget;
        o.clock = [this] { return t; };
        return o;
    }
};

}  // namespace

TEST_CASE("edit clip: positions and source frames agree after cuts") {
    auto tl = recording_timeline();
    const int n = tl->frame_count();
    REQUIRE(n > 300);
    Clip c = Clip::whole(n);
    CHECK(c.frames() == n);
    CHECK(c.segments().size() == 1);
    check_mapping(c);
    std::mt19937 rng(7);
    for (int i = 0; i < 12; ++i) {
        int a = std::uniform_int_distribution<int>(0, c.frames() - 2)(rng);
        int b = std::min(c.frames() - 2, a + std::uniform_int_distribution<int>(0, 20)(rng));
        int before = c.frames();
        c.remove_range(a, b);
        CHECK(c.frames() == before - (b - a + 1));
        check_mapping(c);
    }
    // Segments stay strictly increasing in source order.
    for (std::size_t i = 1; i < c.segments().size(); ++i) CHECK(c.segments()[i].first > c.segments()[i - 1].last + 0);
    CHECK_THROWS_AS(c.source_frame(c.frames()), std::out_of_range);
    CHECK_THROWS_AS(c.remove_range(0, c.frames() - 1), EditError);
    CHECK_THROWS_AS(Clip({{5, 9}, {3, 4}}, n), EditError);
    CHECK_THROWS_AS(Clip({{0, n}}, n), EditError);
}

TEST_CASE("edit clip: in/out follow cuts and trims") {
    Clip c = Clip::whole(1000);
    c.set_in_out(100, 199);
    Clip cut = c;
    cut.remove_range(100, 199);  // cutting exactly in/out: in/out becomes the whole clip
    CHECK(cut.frames() == 900);
    CHECK(cut.in() == 0);
    CHECK(cut.out() == 899);
    Clip before = c;
    before.remove_range(10, 19);  // a cut before in/out shifts it
    CHECK(before.in() == 90);
    CHECK(before.out() == 189);
    Clip overlap = c;
    overlap.remove_range(150, 249);  // out inside the cut collapses onto it
    CHECK(overlap.in() == 100);
    CHECK(overlap.out() == 149);
    Clip trimmed = c;
    trimmed.keep_range(150, 400);
    CHECK(trimmed.in() == 0);
    CHECK(trimmed.out() == 49);
    CHECK(trimmed.source_frame(0) == 150);
    CHECK_THROWS_AS(c.set_in_out(5, 1000), EditError);
}

TEST_CASE("edit commands: each undo restores the exact previous state, each redo the next") {
    FakeClock clock;
    EditSession s(recording_timeline(), clock.options());
    std::vector<EditState> states{s.state()};
    auto step = [&](auto&& f) {
        clock.t += 10;  // far apart: no merging
        f();
        states.push_back(s.state());
        CHECK(states.back() != states[states.size() - 2]);
    };
    int m1 = 0, m2 = 0;
    step([&] { s.set_in_out(40, 90); });
    step([&] { m1 = s.add_marker(60, "grip"); });
    step([&] { m2 = s.add_marker(200, "release"); });
    step([&] { s.cut(s.clip().in(), s.clip().out()); });
    step([&] { s.move_marker(m2, 10); });
    step([&] { s.rename_marker(m2, "let go"); });
    step([&] { s.trim(5, 250); });
    step([&] { s.split(100); });
    step([&] { s.select_clip(1); });
    int m3 = 0;
    step([&] { m3 = s.add_marker(3, "tail"); });
    step([&] { s.rename_marker(m3, "tail end"); });
    step([&] { s.delete_marker(m3); });
    step([&] { s.set_reference(ReferenceMode::AnyBodyVertical); });
    step([&] { s.set_hand(HandType::Left); });
    (void)m1;
    const int steps = static_cast<int>(states.size()) - 1;
    CHECK(s.history().done_count() == steps);
    for (int i = steps; i > 0; --i) {
        s.undo();
        REQUIRE(s.state() == states[static_cast<std::size_t>(i - 1)]);
    }
    CHECK_FALSE(s.can_undo());
    CHECK_THROWS_AS(s.undo(), EditError);
    for (int i = 1; i <= steps; ++i) {
        s.redo();
        REQUIRE(s.state() == states[static_cast<std::size_t>(i)]);
    }
    CHECK_FALSE(s.can_redo());
    s.go_to(3);
    CHECK(s.state() == states[3]);
    s.go_to(steps);
    CHECK(s.state() == states.back());
    // A new command after undo drops the redo steps.
    s.undo(2);
    s.set_in_out(0, 1);
    CHECK_FALSE(s.can_redo());
}

TEST_CASE("edit commands: a command that does not apply changes nothing") {
    EditSession s(recording_timeline());
    EditState before = s.state();
    CHECK_THROWS_AS(s.cut(0, s.clip().frames() - 1), EditError);
    CHECK_THROWS_AS(s.cut(10, s.clip().frames()), EditError);
    CHECK_THROWS_AS(s.split(0), EditError);
    CHECK_THROWS_AS(s.move_marker(42, 3), EditError);
    CHECK_THROWS_AS(s.select_clip(1), EditError);
    CHECK(s.state() == before);
    CHECK(s.history().done_count() == 0);
}

TEST_CASE("edit markers: anchored to source frames across cuts elsewhere, removed with their frames, back on undo") {
    EditSession s(recording_timeline());
    int a = s.add_marker(50, "a");
    int b = s.add_marker(150, "b");
    int src_b = s.clip().source_frame(150);
    s.cut(10, 29);  // before both
    const Marker* mb = s.clip().find_marker(b);
    REQUIRE(mb);
    CHECK(mb->source_frame == src_b);
    CHECK(s.clip().marker_position(*mb) == 130);
    std::string label = s.cut(20, 40);  // holds marker a (now at 30)
    CHECK(label.find("1 marker removed") != std::string::npos);
    CHECK(s.clip().find_marker(a) == nullptr);
    CHECK(s.clip().find_marker(b)->source_frame == src_b);
    s.undo();
    REQUIRE(s.clip().find_marker(a));
    CHECK(s.clip().marker_position(*s.clip().find_marker(a)) == 30);
}

TEST_CASE("edit split: two clips whose frames are the original's, markers and in/out where they fall") {
    EditSession s(recording_timeline());
    s.cut(100, 119);
    std::vector<int> all = s.clip().source_frames();
    int head_marker = s.add_marker(20, "head");
    int tail_marker = s.add_marker(260, "tail");
    s.set_in_out(250, 280);
    s.split(200);
    REQUIRE(s.state().clips.size() == 2);
    const Clip& head = s.state().clips[0];
    const Clip& tail = s.state().clips[1];
    std::vector<int> joined = head.source_frames();
    std::vector<int> t = tail.source_frames();
    joined.insert(joined.end(), t.begin(), t.end());
    CHECK(joined == all);
    CHECK(head.frames() == 200);
    CHECK(head.find_marker(head_marker));
    CHECK_FALSE(head.find_marker(tail_marker));
    CHECK(tail.find_marker(tail_marker));
    CHECK_FALSE(head.has_in_out());
    CHECK(tail.in() == 50);
    CHECK(tail.out() == 80);
    CHECK(tail.name() == "Clip 2");
    CHECK(s.current_clip() == 0);
    s.undo();
    CHECK(s.state().clips.size() == 1);
    CHECK(s.clip().source_frames() == all);
}

TEST_CASE("edit history: drags merge within the window or a gesture, not across it or an undo") {
    FakeClock clock;
    EditSession s(recording_timeline(), clock.options());
    EditState start = s.state();
    for (int i = 0; i < 30; ++i) {
        clock.t += 0.016;
        s.set_in_out(10, 100 + i);
    }
    CHECK(s.history().done_count() == 1);
    CHECK(s.clip().out() == 129);
    clock.t += 2;  // a pause: the next drag is a new step
    s.set_in_out(10, 140);
    CHECK(s.history().done_count() == 2);
    s.undo(2);
    CHECK(s.state() == start);
    s.redo();
    CHECK(s.clip().out() == 129);
    s.redo();

    // A marker drag in a gesture, slow or not, is one step; then a new gesture.
    int id = s.add_marker(5, "m");
    int steps = s.history().done_count();
    s.begin_gesture();
    for (int p = 6; p < 60; ++p) {
        clock.t += 1.5;
        s.move_marker(id, p);
    }
    s.end_gesture();
    CHECK(s.history().done_count() == steps + 1);
    s.begin_gesture();
    s.move_marker(id, 70);
    s.end_gesture();
    CHECK(s.history().done_count() == steps + 2);
    s.undo(2);
    CHECK(s.clip().marker_position(*s.clip().find_marker(id)) == 5);
    // Different keys never merge.
    clock.t += 0.01;
    s.set_in_out(1, 2);
    clock.t += 0.01;
    s.set_reference(ReferenceMode::AnyBodyHorizontal);
    clock.t += 0.01;
    s.set_in_out(1, 3);
    CHECK(s.history().done(s.history().done_count() - 1).label().rfind("In/out", 0) == 0);
    CHECK(s.history().done(s.history().done_count() - 2).label().rfind("Reference", 0) == 0);
}

TEST_CASE("edit history: bounded by its byte budget, oldest dropped into the base state") {
    FakeClock clock;
    const std::size_t budget = 16 * 1024;
    EditSession s(recording_timeline(), clock.options(budget));
    std::mt19937 rng(3);
    for (int i = 0; i < 250; ++i) {
        clock.t += 10;
        int a = std::uniform_int_distribution<int>(0, s.clip().frames() - 3)(rng);
        s.cut(a, a);
        if (i % 3 == 0)
            s.add_marker(std::uniform_int_distribution<int>(0, s.clip().frames() - 1)(rng), "m" + std::to_string(i));
    }
    CHECK(s.history().bytes() <= budget);
    CHECK(s.history().dropped() > 0);
    CHECK(s.history().done_count() < 400);
    // Base state + the kept steps = the state.
    EditSession again(recording_timeline(), s.base_state(), clock.options(budget));
    for (int i = 0; i < s.history().done_count(); ++i)
        again.replay(command_from_json(s.history().done(i).to_json()), false);
    CHECK(again.state() == s.state());
    // Undo all the way goes back to the base state, not further.
    s.undo(s.history().done_count());
    CHECK(s.state() == s.base_state());
}

TEST_CASE("edit labels: source times and frame counts") {
    auto tl = TimestampTimeline::uniform(432000, 120);
    EditSession s(tl);
    CHECK(s.cut(120 * 83 + 48, 120 * 90 - 1) == "Cut 1:23.4-1:30.0 (792 frames)");
    CHECK(format_clock(3723.45) == "1:02:03.5");
    CHECK(format_clock(59.96) == "1:00.0");
    CHECK(s.set_in_out(0, 0) == "In/out 0:00.0-0:00.0 (1 frame)");
}
