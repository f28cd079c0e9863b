// The editor's partial redraw (app/editor/damage.hpp): after every frame of
// a scripted session (play, pause, scrub, hover, a menu, in/out, a cut, its
// undo, a reference switch) the window drawn partially equals, pixel for
// pixel, the same frame drawn whole; a paused, untouched window draws
// nothing again, a playing one only part of the window.
#include "test_util.hpp"

#include "editor/angle_model.hpp"
#include "editor/curves_panel.hpp"
#include "editor/damage.hpp"
#include "editor/editor_app.hpp"
#include "editor/input_script.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <string>

using namespace rosemotion;
using namespace rosemotion::editor;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");

std::string at(float x, float y) { return std::to_string(x) + " " + std::to_string(y); }

// Pixels that differ between two pictures of the same size.
long differing(const render::Image& a, const render::Image& b) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    long n = 0;
    for (std::size_t i = 0; i < a.rgba.size(); i += 4)
        n += a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1] || a.rgba[i + 2] != b.rgba[i + 2];
    return n;
}

// One frame drawn partially, then the same draw data drawn whole: equal.
// Returns the pixels the partial redraw drew.
long frame_equals_full(EditorApp& app) {
    REQUIRE(app.frame(true));
    const render::Image partial = app.last_capture();
    const long damage = app.host().damage_pixels();
    app.host().set_partial_redraw(false);
    app.host().render_frame();  // ImGui's draw data of the frame just run
    const render::Image full = app.host().read_frame();
    app.host().set_partial_redraw(true);
    INFO("frame " << app.frame_index() - 1 << ", " << damage << " pixels drawn again");
    CHECK(differing(partial, full) == 0);
    return damage;
}

}  // namespace

TEST_CASE("ui damage: the partially redrawn window equals a full redraw, frame by frame") {
    HostOptions o;
    o.width = 1280;
    o.height = 720;
    auto app = std::make_unique<EditorApp>(make_headless_host(o), kPinch);
    REQUIRE(app->curves_shown());  // a file with angles opens with its curves
    for (int i = 0; i < 3; ++i) frame_equals_full(*app);
    const long whole = 1280L * 720;

    // Paused and untouched: nothing is drawn again.
    CHECK(frame_equals_full(*app) == 0);

    // Playing: the viewport, playheads and numbers, not the whole window.
    app->set_script(InputScript::parse("key SPACE\n", "play"));
    long most = 0, drawn = 0, total = 0;
    for (int i = 0; i < 20; ++i) {
        most = std::max(most, frame_equals_full(*app));
        REQUIRE(app->host().partial_renderer());
        app->frame(true);  // a partial frame (frame_equals_full ends on a whole one)
        drawn += app->host().partial_renderer()->last_indices_drawn();
        total += app->host().partial_renderer()->last_indices_total();
    }
    CHECK(app->transport().playing());
    CHECK(most > 0);
    CHECK(most < whole / 2);
    // The damaged rectangles draw the triangles that meet them, not every
    // command whole: the curves' thousands of envelope triangles stay out
    // while only their playhead moves. The viewport's picture is a copy,
    // no triangles (damage.hpp, FramebufferImage).
    MESSAGE("playing: " << drawn << " of " << total << " indices drawn in 20 frames");
    CHECK(drawn > 0);
    CHECK(drawn * 4 < total);
    app->set_script(InputScript::parse("key SPACE\n", "pause"));
    for (int i = 0; i < 2; ++i) frame_equals_full(*app);

    // Scrub on the timeline, hover a button, open and close a menu.
    const TimelineGeometry g = app->timeline();
    const float y = g.y0 + (g.y1 - g.y0) * 0.6f;
    std::string s = "mouse " + at(g.x0 + 5, y) + "\ndown left\nwait 1\n";
    for (int i = 1; i <= 8; ++i) s += "mouse " + at(g.x0 + 5 + (g.x1 - g.x0 - 10) * i / 8.0f, y) + "\nwait 1\n";
    s += "up left\nwait 1\nmouse 30 14\nwait 2\ndown left\nwait 1\nup left\nwait 3\nkey ESCAPE\nwait 2\n";
    s += "mouse 640 400\nwait 2\n";
    app->set_script(InputScript::parse(s, "scrub, menu"));
    for (int i = 0; i < 26; ++i) frame_equals_full(*app);

    // In/out, a cut, its undo, a reference switch (the curves change).
    app->transport().seek_frame(20, app->source());
    app->edit([](EditSession& e) { e.set_in_out(20, 50); });
    frame_equals_full(*app);
    app->edit([](EditSession& e) { e.cut(20, 50); });
    for (int i = 0; i < 2; ++i) frame_equals_full(*app);
    app->edit([](EditSession& e) { e.undo(); });
    for (int i = 0; i < 2; ++i) frame_equals_full(*app);
    app->angles().set_reference(ReferenceMode::AnyBodyHorizontal);
    for (int i = 0; i < 3; ++i) frame_equals_full(*app);
    // The curves' envelope was reused while playing and scrubbing: it is
    // computed again only for a new solve, x axis or cut.
    CHECK(app->curves().envelope_builds() < 12);
}

TEST_CASE("ui damage: while a long take's new solve runs, its plot is drawn as it was and only the playhead moves") {
    // A take longer than AngleModel::kBackgroundFrames: its solves run in the background.
    const std::string dir = testutil::scratch_dir("ui_damage_long");
    const std::string take = dir + "/long.take";
    auto r = testutil::run({testutil::exe(), "record", "--source", "synthetic:mix", "--rate", "120",
                            "--as-fast-as-possible", "--duration", "480", "--hand", "right", "--out", take});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    HostOptions o;
    o.width = 1280;
    o.height = 720;
    auto app = std::make_unique<EditorApp>(make_headless_host(o), take);
    const int n = app->source().frames();
    REQUIRE(n > static_cast<int>(AngleModel::kBackgroundFrames));
    app->frame();
    app->angles().wait();
    for (int i = 0; i < 2; ++i) frame_equals_full(*app);
    app->edit([&](EditSession& e) { e.set_in_out(n / 3, n / 3 + n / 20); });
    app->angles().wait();
    for (int i = 0; i < 2; ++i) frame_equals_full(*app);
    const render::Image before = app->last_capture();
    const float head_before = app->timeline().x_of(app->transport().time_s());

    // Pixels of the plot that differ, but for the columns of the playhead
    // (before and now).
    auto plot_changes = [&](const render::Image& a, const render::Image& b, float head_now) {
        const auto p = app->curves().plot();
        long d = 0;
        for (int y = static_cast<int>(p.y) + 1; y < static_cast<int>(p.y + p.h) - 1; ++y)
            for (int x = static_cast<int>(p.x) + 1; x < static_cast<int>(p.x + p.w) - 1; ++x) {
                if (std::abs(x - head_before) < 4 || std::abs(x - head_now) < 4) continue;
                const std::uint8_t *pa = a.pixel(x, y), *pb = b.pixel(x, y);
                d += pa[0] != pb[0] || pa[1] != pb[1] || pa[2] != pb[2];
            }
        return d;
    };
    // The cut: the timeline shows the new clip at once, the curves' new
    // solve runs meanwhile; the plot is the last one, unchanged, and not
    // drawn again (the partial redraw still equals a full one).
    app->edit([&](EditSession& e) { e.cut(n / 3, n / 3 + n / 20); });
    REQUIRE(app->angles().solving());
    frame_equals_full(*app);
    CHECK(app->curves().kept());
    const float head_now = app->timeline().x_of(app->transport().time_s());
    CHECK(plot_changes(before, app->last_capture(), head_now) == 0);
    // Once the solve is in, the curves of the new clip are drawn.
    app->angles().wait();
    frame_equals_full(*app);
    CHECK(!app->curves().kept());
    const long changed = plot_changes(before, app->last_capture(), head_now);
    MESSAGE("plot pixels changed once the new solve was in: " << changed);
    CHECK(changed > 1000);
}
