// The ui tier, viewport and picture exports (issue 11): a click picks a
// joint and the readout shows its name, its three angles in the curves'
// reference (the solve's values), its position and the frame's confidence;
// the reference ghost, a second file as a ghost, the joint trail and labels
// come from the scene builder `rosemotion render` uses; the export panel's
// frame series and contact sheet of the in/out range, with cancel.
#include "render_support.hpp"
#include "test_util.hpp"

#include "editor/angle_model.hpp"
#include "editor/clip_source.hpp"
#include "editor/curves_panel.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"
#include "editor/input_script.hpp"

#include "render/scene_builder.hpp"

#include <doctest/doctest.h>

#include <filesystem>

using namespace rosemotion;
using namespace rosemotion::editor;
namespace fs = std::filesystem;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");

std::unique_ptr<EditorApp> viewport_editor(int w = 1280, int h = 720) {
    HostOptions o;
    o.width = w;
    o.height = h;
    o.time_step_s = 1.0 / 60;
    return std::make_unique<EditorApp>(make_headless_host(o), kPinch);
}

void run_frames(EditorApp& app, int n) {
    for (int i = 0; i < n; ++i) REQUIRE(app.frame());
}

void play(EditorApp& app, const std::string& script, int frames) {
    app.set_script(InputScript::parse(script, "viewport script"));
    run_frames(app, frames);
}

void key_at(EditorApp& app, int position, const std::string& key) {
    app.transport().seek_frame(position, app.source());
    play(app, "key " + key + "\nwait 2\n", 3);
}

std::string at(float x, float y) { return std::to_string(x) + " " + std::to_string(y); }

const render::FigureJoint* find_joint(const render::Scene& s, const std::string& name) {
    for (const auto& f : s.figures)
        for (const auto& j : f.joints)
            if (j.name == name) return &j;
    return nullptr;
}

}  // namespace

TEST_CASE("ui viewport: a click picks a joint, the readout shows its angles, position and confidence") {
    auto app = viewport_editor();
    run_frames(*app, 2);
    const int frame = 60;
    app->transport().seek_frame(frame, app->source());
    run_frames(*app, 2);
    const AngleModel& m = app->angles();
    REQUIRE(m.solved());
    const int node = CurvesPanel::node_named("HandIndex3");
    const std::string name = m.node_name(node);
    const render::Scene scene = app->viewport().scene_of(frame);
    const render::FigureJoint* j = find_joint(scene, name);
    REQUIRE(j != nullptr);
    float x = 0, y = 0;
    REQUIRE(app->viewport().to_window(j->position, scene.radius(), x, y));
    CHECK(app->viewport().pick(frame, x + 1, y - 1).name == name);
    CHECK_FALSE(app->viewport().pick(frame, app->viewport().x() + 3, app->viewport().y() + 3).valid());

    play(*app, "click left " + at(x, y) + "\nwait 2\n", 3);
    REQUIRE(app->viewport().picked().valid());
    CHECK(app->viewport().picked().name == name);
    CHECK(app->transport().frame() == frame);  // a click in the view does not scrub
    const JointReadout r = app->joint_readout();
    CHECK(r.name == name);
    REQUIRE(r.present);
    CHECK(r.position.x == doctest::Approx(j->position.x));
    CHECK(r.position.z == doctest::Approx(j->position.z));
    CHECK(r.confidence == doctest::Approx(app->source().confidence(frame)));
    REQUIRE(r.has_angles);
    const int f = m.frame_of_source(app->source().source_frame(frame));
    REQUIRE(f >= 0);
    for (int a = 0; a < 3; ++a) CHECK(r.angles_deg[static_cast<std::size_t>(a)] == m.value(f, {node, a}));
    // The readout follows the playhead and is drawn inside the viewport.
    app->transport().seek_frame(frame + 20, app->source());
    run_frames(*app, 2);
    const JointReadout r2 = app->joint_readout();
    CHECK(r2.angles_deg[0] == m.value(m.frame_of_source(app->source().source_frame(frame + 20)), {node, 0}));
    const auto rr = app->readout_rect();
    const auto vp = app->layout().viewport;
    CHECK(rr.x >= vp.x);
    CHECK(rr.y + rr.h <= vp.y + vp.h);
    CHECK(rr.w > 200);
    // A click on empty space clears the pick.
    play(*app, "click left " + at(vp.x + 30, vp.y + vp.h * 0.5f) + "\nwait 2\n", 3);
    CHECK_FALSE(app->viewport().picked().valid());
}

TEST_CASE("ui viewport: reference ghost, a second file as ghost, trail and labels are the scene builder's") {
    const std::string dir = testutil::scratch_dir("ui-viewport-ghost");
    auto app = viewport_editor();
    run_frames(*app, 2);
    // A cut first: positions after it show later source frames.
    key_at(*app, 10, "I");
    key_at(*app, 29, "O");
    key_at(*app, 15, "DELETE");
    const int p = 40;
    const int sf = app->source().source_frame(p);
    REQUIRE(sf == 60);
    ViewOptions& o = app->viewport().options();
    o.ghost = GhostMode::Reference;
    o.trail = true;
    o.labels = true;
    const render::Scene s = app->viewport().scene_of(p);
    const render::Animation& anim = app->source().animation();
    render::ViewOptions ro;
    ro.ghost = render::GhostSource::Reference;
    ro.reference = ReferenceMode::FirstFrame;
    ro.trail_joint = "RightHandIndex4_Nub";
    ro.labels = true;
    const render::Scene cli = render::build_scene({anim, std::nullopt}, ro, sf);
    REQUIRE(s.figures.size() == cli.figures.size());
    REQUIRE(!s.ghosts.empty());
    REQUIRE(s.ghosts.size() == cli.ghosts.size());
    CHECK(s.ghosts[0].joints[5].position.y == cli.ghosts[0].joints[5].position.y);
    CHECK(s.figures[0].joints[7].position.x == anim.figures(sf)[0].joints[7].position.x);
    REQUIRE(s.trails.size() == 1);
    // The trail stops at the cut: it starts at the segment's first frame
    // (source frame 30), not in the frames the cut removed.
    REQUIRE(app->source().source_frame(app->source().run_start(p)) == 30);
    REQUIRE(cli.trails.size() == 1);
    CHECK(s.trails[0].points.size() < cli.trails[0].points.size());
    ro.trail_first_frame = app->source().animation_frame(app->source().run_start(p));
    const render::Scene cut = render::build_scene({anim, std::nullopt}, ro, sf);
    REQUIRE(cut.trails.size() == 1);
    CHECK(s.trails[0].points.size() == cut.trails[0].points.size());
    CHECK(s.trails[0].points.front().x == cut.trails[0].points.front().x);
    CHECK(s.trails[0].points.size() > 20);
    CHECK(s.show_labels);

    // Another file as the ghost: its figures at the same recording time.
    const std::string other = testutil::data("corpus/leap/grab.json.lz");
    app->set_ghost(other);
    INFO(app->error_message());
    REQUIRE(app->error_message().empty());
    CHECK(o.ghost == GhostMode::File);
    const render::Scene g = app->viewport().scene_of(p);
    const render::Animation ghost = app->viewport().scene_inputs().ghost.value();
    const auto want = ghost.figures(ghost.nearest_frame(anim.time_s(sf)));
    REQUIRE(g.ghosts.size() == want.size());
    if (!want.empty()) CHECK(g.ghosts[0].joints[9].position.z == want[0].joints[9].position.z);
    // A bad ghost file: the error in the window, the ghost kept.
    write_file_atomic(dir + "/bad.json", "{ nope");
    app->set_ghost(dir + "/bad.json");
    CHECK(app->error_message().find("bad.json") != std::string::npos);
    CHECK(app->viewport().ghost_file() == other);
    play(*app, "key ESCAPE\nwait 2\n", 3);

    // The look: ghost, trail, labels and a picked joint's readout.
    o.ghost = GhostMode::Reference;
    app->transport().seek_frame(p, app->source());
    run_frames(*app, 2);
    const render::Scene now = app->viewport().scene_of(p);
    const render::FigureJoint* j = find_joint(now, "RightHandMiddle3");
    REQUIRE(j != nullptr);
    float x = 0, y = 0;
    REQUIRE(app->viewport().to_window(j->position, now.radius(), x, y));
    play(*app, "click left " + at(x, y) + "\nwait 2\n", 3);
    REQUIRE(app->frame(true));
    auto c = rendertest::check_baseline("ui_viewport_ghost_720", app->last_capture());
    INFO(c.message);
    CHECK(c.ok);
    MESSAGE(c.message);
}

TEST_CASE("ui export: a frame series and a contact sheet of the in/out range, cancel leaves nothing") {
    const std::string dir = testutil::scratch_dir("ui-viewport-series");
    auto app = viewport_editor();
    run_frames(*app, 2);
    key_at(*app, 10, "I");
    key_at(*app, 49, "O");
    ExportPanel& ex = app->export_panel();
    ExportRequest q;
    q.format = ExportFormat::Series;
    q.out = dir + "/series";
    q.png_width = 320;
    q.png_height = 180;
    q.series_step = 5;
    q.positions = app->range_positions();
    REQUIRE(q.positions.size() == 40);
    REQUIRE(ex.start(app->angles_shared(), q, {}, app->picture_fns()));
    CHECK(ex.running());
    int frames = 0;
    while (ex.running()) {
        REQUIRE(app->frame());  // drawn a few per UI frame; the UI keeps going
        ++frames;
    }
    INFO(ex.error());
    REQUIRE(ex.error().empty());
    const auto files = testutil::list_dir(dir + "/series", ".png");
    REQUIRE(files.size() == 8);
    CHECK(fs::path(files.front()).filename() == "frame_000011.png");
    CHECK(fs::path(files.back()).filename() == "frame_000046.png");
    const render::Image first = render::read_png(files.front());
    CHECK(first.width == 320);
    CHECK(first.height == 180);
    CHECK(testutil::list_dir(dir).size() == 1);  // only the series folder
    // The same pictures as `rosemotion render --frames` of that range with
    // the viewport's camera angles: the same names, images within the
    // render tier's tolerance (render_support.hpp).
    {
        const render::Camera& cam = app->viewport().camera();
        char camera[96];
        std::snprintf(camera, sizeof camera, "%.17g,%.17g", cam.azimuth_deg, cam.elevation_deg);
        const std::string cli_dir = dir + "/../ui-viewport-series-cli";
        fs::remove_all(cli_dir);
        auto r = testutil::run({testutil::exe(), "render", kPinch, "--frames", "11:50:5", "--size", "320x180",
                                "--camera", camera, "--out", cli_dir, "--quiet"});
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        const auto cli_files = testutil::list_dir(cli_dir, ".png");
        REQUIRE(cli_files.size() == files.size());
        for (std::size_t i = 0; i < files.size(); ++i) {
            CHECK(fs::path(cli_files[i]).filename() == fs::path(files[i]).filename());
            const render::ImageDiff d = render::compare_images(
                render::read_png(cli_files[i]), render::read_png(files[i]), rendertest::kChannelThreshold);
            INFO(files[i] << ": " << d.differing << " pixels differ, mean " << d.mean_abs_diff);
            REQUIRE(d.same_size);
            CHECK(d.differing_fraction() <= rendertest::kMaxDifferingFraction);
            CHECK(d.mean_abs_diff <= rendertest::kMaxMeanAbsDiff);
        }
        // Not trivially equal: the frames differ from each other (the hand moves).
        CHECK(render::compare_images(render::read_png(files.front()), render::read_png(files.back()), 24).differing >
              200);
    }

    // A folder that is not empty is refused; cancel removes what was drawn.
    CHECK_FALSE(ex.start(app->angles_shared(), q, {}, app->picture_fns()));
    CHECK(ex.error().find("not an empty folder") != std::string::npos);
    q.out = dir + "/cancelled";
    q.series_step = 1;
    REQUIRE(ex.start(app->angles_shared(), q, {}, app->picture_fns()));
    ex.step(0);  // one frame drawn
    ex.cancel();
    run_frames(*app, 2);
    CHECK_FALSE(ex.running());
    CHECK(ex.status().find("cancelled") != std::string::npos);
    CHECK_FALSE(fs::exists(q.out));
    CHECK(testutil::list_dir(dir).size() == 1);

    // Contact sheet: 3 x 2 cells over the range, the CLI's layout.
    q.format = ExportFormat::Sheet;
    q.out = dir + "/sheet.png";
    q.sheet_columns = 3;
    q.sheet_rows = 2;
    q.png_width = 240;
    q.png_height = 180;
    REQUIRE(ex.start(app->angles_shared(), q, {}, app->picture_fns()));
    ex.wait();
    REQUIRE(ex.error().empty());
    const render::Image sheet = render::read_png(q.out);
    const render::SheetLayout layout = render::contact_sheet_layout(6, 3, 240, 180);
    CHECK(sheet.width == layout.width);
    CHECK(sheet.height == layout.height);
    long coloured = 0;
    for (int yy = 0; yy < sheet.height; ++yy)
        for (int xx = 0; xx < sheet.width; ++xx) {
            const auto* px = sheet.pixel(xx, yy);
            if (std::max({px[0], px[1], px[2]}) - std::min({px[0], px[1], px[2]}) > 60) ++coloured;
        }
    CHECK(coloured > 2000);  // six hands
    render::write_png(dir + "/../ui-viewport-sheet.png", sheet);
}
