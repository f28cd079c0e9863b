// The ui tier, editing (issue 11): a scripted headless session on the
// bundled recording through the real editor code: in/out with I and O, cut,
// undo/redo, split, markers, trim, a drag of the in point as one history
// step, a click on the history panel, saving the edit (.rmedit) and opening
// it again with EditFile::open, and a screenshot baseline of the edited
// timeline (render tier tolerance, ROSEMOTION_ACCEPT_IMAGES=1 accepts).
#include "render_support.hpp"
#include "test_util.hpp"

#include "editor/clip_source.hpp"
#include "editor/editor_app.hpp"
#include "editor/input_script.hpp"

#include "edit/edit_file.hpp"

#include <doctest/doctest.h>

#include <filesystem>

using namespace rosemotion;
using namespace rosemotion::editor;
namespace fs = std::filesystem;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");

std::unique_ptr<EditorApp> editor_on_pinch() {
    HostOptions o;
    o.width = 1280;
    o.height = 720;
    o.time_step_s = 1.0 / 60;
    return std::make_unique<EditorApp>(make_headless_host(o), kPinch);
}

void play(EditorApp& app, const std::string& script, int frames) {
    app.set_script(InputScript::parse(script, "edit script"));
    for (int i = 0; i < frames; ++i) REQUIRE(app.frame());
}

// Seeks the playhead to a clip position, then presses a key (and lets it go).
void key_at(EditorApp& app, int position, const std::string& key) {
    app.transport().seek_frame(position, app.source());
    play(app, "key " + key + "\nwait 2\n", 3);
}

std::string at(float x, float y) { return std::to_string(x) + " " + std::to_string(y); }

std::shared_ptr<const FrameTimeline> load_timeline(const std::string& path) {
    return std::make_shared<MotionSourceTimeline>(*open_motion_source(path));
}

}  // namespace

TEST_CASE("ui: in/out keys, cut, undo/redo, split, markers, trim, history clicks and saving the edit") {
    auto app = editor_on_pinch();
    play(*app, "", 2);
    const int n = app->source().frames();
    REQUIRE(n > 120);
    CHECK_FALSE(app->session().modified());

    key_at(*app, 30, "I");
    key_at(*app, 59, "O");
    CHECK(app->source().clip().in() == 30);
    CHECK(app->source().clip().out() == 59);
    CHECK(app->session().modified());

    // Cut: the range is gone from the clip, the timeline and playback.
    key_at(*app, 40, "DELETE");
    const std::vector<Segment> cut{{0, 29}, {60, n - 1}};
    CHECK(app->source().clip().segments() == cut);
    CHECK(app->source().frames() == n - 30);
    CHECK(app->source().source_frame(30) == 60);
    CHECK(app->transport().frame() == 30);  // the playhead waits at the cut
    CHECK(app->source().time_s(30) > app->source().time_s(29));
    CHECK(app->source().time_s(30) - app->source().time_s(29) < 0.05);  // no hole in clip time
    CHECK(app->source().duration_s() < app->source().file().duration_s() - 0.4);
    play(*app, "key END\nwait 2\n", 3);
    CHECK(app->transport().frame() == n - 31);

    // Undo restores the whole take with its in/out; redo cuts again.
    play(*app, "key ctrl+z\nwait 2\n", 3);
    CHECK(app->source().frames() == n);
    CHECK(app->source().clip().segments() == std::vector<Segment>{{0, n - 1}});
    CHECK(app->source().clip().in() == 30);
    CHECK(app->source().clip().out() == 59);
    play(*app, "key ctrl+shift+z\nwait 2\n", 3);
    CHECK(app->source().clip().segments() == cut);

    // Split at the playhead: two clips, the head is edited.
    key_at(*app, 20, "S");
    REQUIRE(app->session().state().clips.size() == 2);
    CHECK(app->source().frames() == 20);
    CHECK(app->session().state().clips[1].frames() == n - 50);

    // A marker at position 8, then trim to [4, 12]: the marker follows its frame.
    key_at(*app, 8, "M");
    REQUIRE(app->source().clip().markers().size() == 1);
    const int marker_id = app->source().clip().markers()[0].id;
    CHECK(app->source().clip().markers()[0].source_frame == 8);
    key_at(*app, 4, "I");
    key_at(*app, 12, "O");
    key_at(*app, 12, "T");
    CHECK(app->source().frames() == 9);
    CHECK(app->source().clip().segments() == std::vector<Segment>{{4, 12}});
    CHECK(app->source().clip().marker_position(app->source().clip().markers()[0]) == 4);
    CHECK(app->transport().frame() == 0);

    // Dragging the in bracket over several frames is one history step.
    key_at(*app, 2, "I");
    const int steps = app->session().history().done_count();
    {
        play(*app, "", 1);
        const TimelineGeometry g = app->timeline();
        const float xi = g.x_of(app->source().time_s(2)) + 1;
        const float x2 = g.x_of(app->source().time_s(4)), x3 = g.x_of(app->source().time_s(6));
        const float y = g.y0 + 6;
        play(*app,
             "mouse " + at(xi, y) + "\nwait 1\ndown left\nwait 1\nmouse " + at(x2, y) + "\nwait 1\nmouse " + at(x3, y) +
                 "\nwait 1\nup left\nwait 2\n",
             7);
        CHECK(app->source().clip().in() == 6);
        CHECK(app->session().history().done_count() == steps + 1);
        CHECK(app->transport().frame() == 2);  // the drag did not scrub
    }

    // A click on the history panel goes back: entry 6 = after I, O, cut, split, marker, I
    // (the panel shows the newest steps; entry 6 is among them).
    const int done = app->session().history().done_count();
    REQUIRE(app->history_rows().size() == static_cast<std::size_t>(done + 1));
    {
        // The list shows a few steps around the current (the newest); the wheel scrolls it up to entry 6.
        for (int i = 0; i < 12 && app->history_rows()[6].h <= 0; ++i) {
            const LayoutRects::Rect cur = app->history_rows()[static_cast<std::size_t>(done)];
            REQUIRE(cur.h > 0);
            play(*app, "mouse " + at(cur.x + 20, cur.y + cur.h / 2) + "\nwheel 1\nwait 2\n", 3);
        }
        const LayoutRects::Rect r = app->history_rows()[6];
        REQUIRE(r.h > 0);
        play(*app, "click left " + at(r.x + 20, r.y + r.h / 2) + "\nwait 2\n", 3);
        CHECK(app->session().history().done_count() == 6);
        CHECK(app->source().frames() == 20);
        CHECK(app->source().clip().in() == 4);
        // A click on a later (undone, greyed) entry redoes up to it: entry 8 = after the trim.
        REQUIRE(app->history_rows().size() == static_cast<std::size_t>(done + 1));
        const LayoutRects::Rect r8 = app->history_rows()[8];
        REQUIRE(r8.h > 0);  // in view: the list keeps the current step in view
        play(*app, "click left " + at(r8.x + 20, r8.y + r8.h / 2) + "\nwait 2\n", 3);
        CHECK(app->session().history().done_count() == 8);
        CHECK(app->session().history().undone_count() == done - 8);
        CHECK(app->source().frames() == 9);
        CHECK(app->source().clip().segments() == std::vector<Segment>{{4, 12}});
        // ... then the newest entry (everything redone), back to 6 with the keys, and to 8 with redo.
        const LayoutRects::Rect rl = app->history_rows()[static_cast<std::size_t>(done)];
        REQUIRE(rl.h > 0);
        play(*app, "click left " + at(rl.x + 20, rl.y + rl.h / 2) + "\nwait 2\n", 3);
        CHECK(app->session().history().done_count() == done);
        CHECK_FALSE(app->session().can_redo());
        CHECK(app->source().clip().in() == 6);
        play(*app, "key ctrl+z\nwait 2\nkey ctrl+z\nwait 2\nkey ctrl+z\nwait 2\nkey ctrl+z\nwait 2\n", 12);
        CHECK(app->session().history().done_count() == done - 4);
        app->edit([&](EditSession& e) { e.go_to(6); });
        play(*app, "key ctrl+shift+z\nwait 2\nkey ctrl+shift+z\nwait 2\n", 6);
        CHECK(app->session().history().done_count() == 8);
        CHECK(app->session().history().undone_count() == done - 8);
        CHECK(app->source().frames() == 9);
    }

    // Save, reopen with EditFile::open: the same clip, the same history.
    const std::string dir = testutil::scratch_dir("ui-edit");
    const std::string path = dir + "/pinch.rmedit";
    REQUIRE(app->save_edit(path));
    CHECK_FALSE(app->session().modified());
    CHECK(app->edit_path() == path);
    {
        auto file = EditFile::open(path, load_timeline);
        CHECK(file->session().clip() == app->source().clip());
        CHECK(file->session().state() == app->session().state());
        CHECK(file->session().history().done_count() == 8);
        CHECK(file->session().history().undone_count() == done - 8);
        CHECK(file->session().clip().find_marker(marker_id) != nullptr);
    }
    // Edits after a save are journaled to the file; Ctrl+S compacts it; undo still reaches the first step.
    key_at(*app, 3, "M");
    CHECK(app->session().modified());
    play(*app, "key ctrl+s\nwait 2\n", 3);
    CHECK_FALSE(app->session().modified());
    {
        auto file = EditFile::open(path, load_timeline);
        CHECK(file->session().clip().markers().size() == 2);
        CHECK(file->session().state() == app->session().state());
    }
    app->edit([](EditSession& e) { e.go_to(0); });
    CHECK(app->source().frames() == n);
}

TEST_CASE("ui: edit errors show in the window and change nothing") {
    auto app = editor_on_pinch();
    play(*app, "", 2);
    const int n = app->source().frames();
    key_at(*app, 40, "DELETE");  // no in/out yet
    CHECK(app->source().frames() == n);
    CHECK(app->edit_message().find("in and out") != std::string::npos);
    key_at(*app, 0, "S");  // a split before the first frame does not apply
    CHECK(app->session().state().clips.size() == 1);
    CHECK_FALSE(app->edit_message().empty());
    CHECK_FALSE(app->session().can_undo());
}

TEST_CASE("ui: the edited timeline matches its baseline (1280x720: in/out, a cut, markers, history)") {
    auto app = editor_on_pinch();
    play(*app, "", 2);
    const int n = app->source().frames();
    key_at(*app, 40, "I");
    key_at(*app, 60, "O");
    key_at(*app, 50, "DELETE");  // cut 40..60
    key_at(*app, 15, "M");
    key_at(*app, 80, "M");
    app->edit([&](EditSession& e) { e.rename_marker(e.clip().markers()[0].id, "pinch start"); });
    key_at(*app, 55, "I");
    key_at(*app, n - 40, "O");
    app->transport().seek_frame(70, app->source());
    play(*app, "", 2);
    REQUIRE(app->frame(true));
    const render::Image& img = app->last_capture();
    render::write_png(testutil::scratch_dir("ui-edit-shot") + "/edited_720.png", img);
    auto c = rendertest::check_baseline("ui_edit_timeline_720", img);
    INFO(c.message);
    CHECK(c.ok);
    MESSAGE(c.message);
}
