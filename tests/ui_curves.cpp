// The ui tier, curves and export (issue 11): the editor headless (OSMesa,
// fixed 1/60 s step, scripted input) showing joint-angle curves; switching
// the reference with the toolbar re-solves as `rosemotion convert
// --reference` does; the range-of-motion table equals the min/max of the
// CLI's CSV; the export panel writes BVH, CSV and AnyBody files equal to the
// CLI's; a screenshot baseline.
#include "render_support.hpp"
#include "test_util.hpp"
#include "two_hand_take.hpp"

#include "editor/angle_model.hpp"
#include "editor/curves_panel.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"
#include "editor/input_script.hpp"

#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

using namespace rosemotion;
using namespace rosemotion::editor;
namespace fs = std::filesystem;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json.lz");

std::unique_ptr<EditorApp> curves_editor(int w = 1280, int h = 720) {
    HostOptions o;
    o.width = w;
    o.height = h;
    o.time_step_s = 1.0 / 60;
    auto app = std::make_unique<EditorApp>(make_headless_host(o), kPinch);
    app->curves_shown() = true;
    return app;
}

// An editor at 1280x720 on `file`, a fixed 1/60 s step.
std::unique_ptr<EditorApp> editor_on(const std::string& file) {
    HostOptions o;
    o.width = 1280;
    o.height = 720;
    o.time_step_s = 1.0 / 60;
    return std::make_unique<EditorApp>(make_headless_host(o), file);
}

// The export panel's form as `format` to `out`, over the in/out range of
// the current clip, as the Export button starts it; waits, the UI drawing.
void export_form(EditorApp& app, ExportRequest q, ExportFormat format, const std::string& out) {
    ExportPanel& ex = app.export_panel();
    q.format = format;
    q.out = out;
    q.source_frames = app.range_frames();
    ex.fill_clip(q);
    REQUIRE(ex.start(app.angles_shared(), q));
    while (ex.running()) REQUIRE(app.frame());
    ex.wait();
    INFO(ex.error());
    REQUIRE(ex.error().empty());
}

void run_frames(EditorApp& app, int n) {
    for (int i = 0; i < n; ++i) REQUIRE(app.frame());
}

void play(EditorApp& app, const std::string& script, int frames) {
    app.set_script(InputScript::parse(script, "test script"));
    run_frames(app, frames);
}

std::string at(float x, float y) { return std::to_string(x) + " " + std::to_string(y); }

// The CLI's CSV (frame,time_s,joint,x_deg,y_deg,z_deg): joint -> per frame (x, y, z).
using CsvAngles = std::map<std::string, std::vector<std::array<double, 3>>>;
// A CSV the CLI wrote: note lines ('#') skipped, the header checked.
CsvAngles read_cli_csv(const std::string& path) {
    std::istringstream in(read_file(path));
    std::string line;
    while (std::getline(in, line) && line.rfind('#', 0) == 0) {}
    // Conditioned takes add a "filled" column (gap filling).
    REQUIRE((line == "frame,time_s,joint,x_deg,y_deg,z_deg" || line == "frame,time_s,joint,x_deg,y_deg,z_deg,filled"));
    CsvAngles a;
    while (std::getline(in, line)) {
        std::stringstream ls(line);
        std::string frame, time, joint, x, y, z;
        std::getline(ls, frame, ',');
        std::getline(ls, time, ',');
        std::getline(ls, joint, ',');
        std::getline(ls, x, ',');
        std::getline(ls, y, ',');
        std::getline(ls, z, ',');
        // Empty cells: not measured (the wrist and elbow without arm data).
        auto num = [](const std::string& v) { return v.empty() ? std::nan("") : std::stod(v); };
        a[joint].push_back({num(x), num(y), num(z)});
    }
    return a;
}

// The CLI's CSV of the whole recording with its default arm rule, which the
// curves follow: the wrist and elbow of frames without arm data are not
// measured (empty cells; the curves have gaps there).
CsvAngles cli_csv(const std::string& reference, const std::string& dir) {
    const std::string out = dir + "/cli-" + reference + ".csv";
    auto r = testutil::run({testutil::exe(), "convert", kPinch, out, "--reference", reference});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    return read_cli_csv(out);
}

// Every shown value of every node equals the CLI's CSV (9 decimals).
void check_equal_to_cli(const AngleModel& m, const CsvAngles& cli) {
    for (int node = 0; node < kHandNodes; ++node) {
        const auto it = cli.find(m.node_name(node));
        REQUIRE(it != cli.end());
        REQUIRE(static_cast<int>(it->second.size()) == m.frames());
        for (int f = 0; f < m.frames(); ++f)
            for (int axis = 0; axis < 3; ++axis) {
                const double want = it->second[static_cast<std::size_t>(f)][static_cast<std::size_t>(axis)];
                if (std::isnan(want)) {  // not measured: a gap in the curve
                    REQUIRE(std::isnan(m.value(f, {node, axis})));
                    REQUIRE(!m.measured(f, {node, axis}));
                } else {
                    REQUIRE(std::abs(m.value(f, {node, axis}) - want) <= 1e-8);
                }
            }
    }
}

std::string bytes(const std::string& path) { return read_file(path); }

}  // namespace

TEST_CASE("ui curves: shown, and the reference combo re-solves as the CLI's --reference") {
    const std::string dir = testutil::scratch_dir("ui_curves_reference");
    auto app = curves_editor();
    run_frames(*app, 3);
    AngleModel& m = app->angles();
    REQUIRE(m.available());
    REQUIRE(m.solved());
    CHECK(m.options().reference == ReferenceMode::FirstFrame);
    check_equal_to_cli(m, cli_csv("first-frame", dir));
    const auto plot = app->curves().plot();
    CHECK(plot.w > 600);
    CHECK(plot.h > 100);
    // Same time axis as the timeline.
    CHECK(plot.x == doctest::Approx(app->timeline().x0));
    CHECK(plot.x + plot.w == doctest::Approx(app->timeline().x1));

    // Click the combo, then its second and third items.
    const std::pair<int, const char*> modes[] = {{1, "anybody-horizontal"}, {2, "anybody-vertical"}};
    for (auto [item, name] : modes) {
        const auto c = app->curves().reference_combo();
        const double before = m.value(m.frames() / 2, {CurvesPanel::node_named("HandIndex2"), 0});
        play(*app,
             "click left " + at(c.x + c.w / 2, c.y + c.h / 2) + "\nwait 2\nmouse " +
                 at(c.x + c.w / 2, app->curves().reference_item_y(item)) + "\nwait 2\nclick left\n",
             8);
        INFO("combo " << c.x << "," << c.y << " " << c.w << "x" << c.h << " item y "
                      << app->curves().reference_item_y(item));
        REQUIRE(m.options().reference == static_cast<ReferenceMode>(item));
        CHECK(m.value(m.frames() / 2, {CurvesPanel::node_named("HandIndex2"), 0}) != before);
        check_equal_to_cli(m, cli_csv(name, dir));
    }
}

TEST_CASE("ui curves: dragging in the plot scrubs") {
    auto app = curves_editor();
    run_frames(*app, 3);
    const auto p = app->curves().plot();
    const TimelineGeometry g = app->timeline();
    const float y = p.y + p.h / 2;
    play(*app,
         "mouse " + at(p.x + p.w * 0.25f, y) + "\ndown left\nwait 2\nmouse " + at(p.x + p.w * 0.75f, y) +
             "\nwait 2\nup left\n",
         7);
    const MotionSource& s = app->source();
    CHECK(app->transport().frame() == s.nearest_frame(g.time_at(p.x + p.w * 0.75f)));
    CHECK(app->transport().frame() > s.frames() / 2);
}

TEST_CASE("ui curves: the envelope's min/max over any span equals a scan of the values") {
    // A recording without arm data (its wrist and elbow not measured) and a
    // synthetic take with it (the elbow's pronation is 95 + Z in the AnyBody files).
    const std::string dir = testutil::scratch_dir("ui_curves_envelope");
    const std::string take = dir + "/arm.take";
    auto rec = testutil::run({testutil::exe(), "record", "--source", "synthetic:mix", "--rate", "120",
                              "--as-fast-as-possible", "--duration", "20", "--hand", "right", "--out", take});
    REQUIRE_MESSAGE(rec.exit_code == 0, rec.err);
    for (const std::string& file : {kPinch, take}) {
        HostOptions o;
        o.width = 1280;
        o.height = 720;
        auto app = std::make_unique<EditorApp>(make_headless_host(o), file);
        app->curves_shown() = true;
        run_frames(*app, 1);
        AngleModel& m = app->angles();
        m.wait();
        REQUIRE(m.frames() > 100);
        // Degrees and the AnyBody files' values (shifted, negated, rounded:
        // the envelope derives those from the degrees' extremes), every axis
        // of a finger, the wrist and the elbow.
        int compared = 0;
        for (bool anybody : {false, true}) {
            m.set_anybody_values(anybody);
            for (const std::string node : {"HandMiddle2", "HandThumb2", "Hand", "Elbow"})
                for (int axis = 0; axis < 3; ++axis) {
                    const CurveKey k{CurvesPanel::node_named(node), axis};
                    for (auto [f0, f1] : {std::pair{0, m.frames()},
                                          {3, 17},
                                          {5, 300},
                                          {17, 18},
                                          {16, 272},
                                          {100, 2000},
                                          {4095, 4097 + 256}}) {
                        f1 = std::min(f1, m.frames());
                        if (f0 >= f1) continue;
                        double lo, hi, slo = 1e300, shi = -1e300;
                        m.min_max(k, f0, f1, lo, hi);
                        for (int f = f0; f < f1; ++f)
                            if (!std::isnan(m.value(f, k)))
                                slo = std::min(slo, m.value(f, k)), shi = std::max(shi, m.value(f, k));
                        INFO(file << ": " << node << " axis " << axis << (anybody ? " AnyBody" : " degrees")
                                  << " frames " << f0 << "-" << f1);
                        if (slo > shi) {  // nothing measured there
                            CHECK(lo > hi);
                            continue;
                        }
                        ++compared;
                        CHECK(lo == doctest::Approx(slo).epsilon(1e-6));
                        CHECK(hi == doctest::Approx(shi).epsilon(1e-6));
                    }
                }
        }
        m.set_anybody_values(false);
        CHECK(compared > 40);
    }
}

TEST_CASE("ui curves: the range-of-motion table equals the min/max of the CLI's CSV") {
    const std::string dir = testutil::scratch_dir("ui_curves_rom");
    auto app = curves_editor();
    app->curves().rom_open = true;
    run_frames(*app, 3);
    const AngleModel& m = app->angles();
    const CsvAngles cli = cli_csv("first-frame", dir);
    const auto rows = m.rom(app->curves().curves);
    REQUIRE(rows.size() == app->curves().curves.size());
    for (const RomRow& r : rows) {
        const auto& col = cli.at(m.node_name(r.key.node));
        double lo = 1e300, hi = -1e300;
        for (const auto& v : col)
            if (!std::isnan(v[static_cast<std::size_t>(r.key.axis)]))
                lo = std::min(lo, v[static_cast<std::size_t>(r.key.axis)]),
                hi = std::max(hi, v[static_cast<std::size_t>(r.key.axis)]);
        if (lo > hi) {  // never measured (the wrist without arm data): no range, empty CSV cells
            CHECK(std::isnan(r.min));
            continue;
        }
        CHECK(r.min == doctest::Approx(lo).epsilon(1e-9));
        CHECK(r.max == doctest::Approx(hi).epsilon(1e-9));
        CHECK(r.range() > 0);
    }
    const std::string csv = m.rom_csv(app->curves().curves);
    CHECK(csv.rfind("joint,axis,min_deg,max_deg,range_deg\n", 0) == 0);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == static_cast<long>(rows.size()) + 1);
}

TEST_CASE("ui export: BVH, CSV and AnyBody from the panel equal rosemotion convert") {
    const std::string dir = testutil::scratch_dir("ui_curves_export");
    auto app = curves_editor();
    run_frames(*app, 2);
    ExportPanel& ex = app->export_panel();
    struct Case {
        ExportFormat format;
        std::string name;
        std::vector<std::string> cli;
        ReferenceMode reference;
        BvhChannels channels;
    };
    const Case cases[] = {
        {ExportFormat::Bvh, "rot.bvh", {}, ReferenceMode::FirstFrame, BvhChannels::Rotation},
        {ExportFormat::Bvh,
         "pos-vert.bvh",
         {"--channels", "position", "--reference", "anybody-vertical"},
         ReferenceMode::AnyBodyVertical,
         BvhChannels::Position},
        {ExportFormat::Csv,
         "angles.csv",
         {"--reference", "anybody-horizontal"},
         ReferenceMode::AnyBodyHorizontal,
         BvhChannels::Rotation},
    };
    for (const Case& c : cases) {
        ExportRequest q;
        q.format = c.format;
        q.out = dir + "/editor-" + c.name;
        q.options.reference = c.reference;
        q.channels = c.channels;
        q.source_frames = app->range_frames();
        REQUIRE(ex.start(app->angles_shared(), q));
        while (ex.running()) REQUIRE(app->frame());  // the UI keeps drawing
        ex.wait();
        INFO(ex.error());
        REQUIRE(ex.error().empty());
        // Both with the default arm rule: not measured without arm data
        // (docs/skeleton.md 6.1).
        std::vector<std::string> argv = {testutil::exe(), "convert", kPinch, dir + "/cli-" + c.name};
        argv.insert(argv.end(), c.cli.begin(), c.cli.end());
        auto r = testutil::run(argv);
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        CHECK(bytes(q.out) == bytes(dir + "/cli-" + c.name));
    }
    // AnyBody folder.
    ExportRequest q;
    q.format = ExportFormat::AnyBody;
    q.out = dir + "/editor-anybody";
    q.options.reference = ReferenceMode::AnyBodyHorizontal;
    q.source_frames = app->range_frames();
    REQUIRE(ex.start(app->angles_shared(), q));
    ex.wait();
    REQUIRE(ex.error().empty());
    auto r = testutil::run({testutil::exe(), "convert", kPinch, dir + "/cli-anybody", "--to", "anybody"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    const auto files = testutil::list_dir(dir + "/cli-anybody", ".any");
    REQUIRE(files.size() == 9);
    for (const std::string& path : files) {
        const std::string f = fs::path(path).filename().string();
        CHECK(bytes(dir + "/editor-anybody/" + f) == bytes(dir + "/cli-anybody/" + f));
    }

    // A failed export names the file and leaves nothing behind.
    q.format = ExportFormat::Bvh;
    q.out = dir + "/no-such-folder/x.bvh";
    REQUIRE(ex.start(app->angles_shared(), q));
    ex.wait();
    CHECK(ex.error().find("no-such-folder") != std::string::npos);
    CHECK(!fs::exists(q.out));
}

TEST_CASE("ui export: Hand Both, the default for a two-hand take, writes the files of convert --hand both") {
    const std::string dir = testutil::scratch_dir("ui_export_both");
    const std::string take = testutil::write_two_hand_take(dir);
    auto app = editor_on(take);
    run_frames(*app, 2);
    ExportPanel& ex = app->export_panel();
    CHECK(ex.form.both_hands);  // two hands in the file: both, as convert without --hand
    ex.open = true;
    ex.form.format = ExportFormat::Csv;
    run_frames(*app, 3);
    REQUIRE(app->frame(true));
    write_file_atomic(dir + "/export-both.png", render::encode_png(app->last_capture()));
    for (const char* name : {"both.csv", "both.bvh", "both.glb"}) {
        const std::string ext = fs::path(name).extension().string();
        const std::string out = dir + "/editor-" + name;
        export_form(*app, ex.form,
                    ext == ".csv"   ? ExportFormat::Csv
                    : ext == ".bvh" ? ExportFormat::Bvh
                                    : ExportFormat::Gltf,
                    out);
        // 133 right-hand frames, the left missing in frames 40-49.
        CHECK(ex.status().find("(both hands, 133 right, 123 left frames") != std::string::npos);
        if (ext != ".csv") CHECK(ex.status().find("frames 40-49") != std::string::npos);
        auto r = testutil::run({testutil::exe(), "convert", take, dir + "/cli-" + name});
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        CHECK(r.out.find("both hands") != std::string::npos);
        CHECK(bytes(out) == bytes(dir + "/cli-" + name));
    }
    // One hand chosen: the right hand's file, as convert --hand right.
    ExportRequest right = ex.form;
    right.both_hands = false;
    right.options.hand = HandType::Right;
    export_form(*app, right, ExportFormat::Csv, dir + "/editor-right.csv");
    REQUIRE(testutil::run({testutil::exe(), "convert", take, dir + "/cli-right.csv", "--hand", "right"}).exit_code ==
            0);
    CHECK(bytes(dir + "/editor-right.csv") == bytes(dir + "/cli-right.csv"));
    // A one-hand file opens with one hand chosen.
    REQUIRE(app->open_file(kPinch));
    CHECK(!app->export_panel().form.both_hands);
}

TEST_CASE("ui curves: a take of the left hand alone opens on the left hand, its export is convert --hand left") {
    const std::string dir = testutil::scratch_dir("ui_left_only");
    const std::string take = dir + "/left.take";
    {
        const Take pinch = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
        TakeWriter w(take, TakeMetadata{});
        for (Frame f : pinch.frames) {
            for (Hand& h : f.hands) h = mirror_x(h);  // a real left hand (docs/skeleton.md 5)
            w.append(f);
        }
        w.close(TakeEnd{"test", 0, 0, static_cast<std::int64_t>(pinch.frames.size()), 0, 0, ""});
    }
    auto app = editor_on(take);
    run_frames(*app, 3);
    CHECK(app->angles().options().hand == HandType::Left);
    CHECK(app->angles().error().empty());
    CHECK(app->angles().result().frames() == 133);
    ExportPanel& ex = app->export_panel();
    CHECK_FALSE(ex.form.both_hands);
    CHECK(ex.form.options.hand == HandType::Left);
    export_form(*app, ex.form, ExportFormat::Csv, dir + "/editor.csv");
    auto r = testutil::run({testutil::exe(), "convert", take, dir + "/cli.csv", "--hand", "left"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    CHECK(bytes(dir + "/editor.csv") == bytes(dir + "/cli.csv"));
    // The right hand chosen in the curves stays chosen for a file that has it.
    REQUIRE(app->open_file(kPinch));
    run_frames(*app, 2);
    CHECK(app->angles().options().hand == HandType::Right);
}

TEST_CASE("ui files: an edit opens on its own hand and reference, its export is convert of the edit") {
    const std::string dir = testutil::scratch_dir("ui_edit_settings");
    const std::string take = testutil::write_two_hand_take(dir);
    auto app = editor_on(take);
    run_frames(*app, 2);
    app->session().set_hand(HandType::Left);
    app->session().set_reference(ReferenceMode::AnyBodyHorizontal);
    const std::string edit = dir + "/two.rmedit";
    REQUIRE(app->save_edit(edit));
    REQUIRE(app->open_file(kPinch));
    run_frames(*app, 2);
    REQUIRE(app->open_file(edit));
    run_frames(*app, 3);
    CHECK(app->angles().options().hand == HandType::Left);
    CHECK(app->angles().options().reference == ReferenceMode::AnyBodyHorizontal);
    CHECK(app->angles().error().empty());
    ExportPanel& ex = app->export_panel();
    CHECK_FALSE(ex.form.both_hands);  // an edit's hand, as convert of it
    export_form(*app, ex.form, ExportFormat::Csv, dir + "/editor.csv");
    auto r = testutil::run({testutil::exe(), "convert", edit, dir + "/cli.csv"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    CHECK(r.out.find("left hand, anybody-horizontal reference") != std::string::npos);
    CHECK(bytes(dir + "/editor.csv") == bytes(dir + "/cli.csv"));
}

TEST_CASE("ui export: the report and the comparison are the command line's, written in the background") {
    const std::string dir = testutil::scratch_dir("ui_export_report");
    auto app = curves_editor();
    run_frames(*app, 2);
    ExportPanel& ex = app->export_panel();
    auto run_export_of = [&](ExportRequest q) {
        q.cli = testutil::exe();
        q.source_frames = app->range_frames();
        REQUIRE(ex.start(app->angles_shared(), q));
        while (ex.running()) REQUIRE(app->frame());  // the UI keeps drawing while the child runs
        ex.wait();
    };
    // Report of the in/out range: the bytes `rosemotion report` writes for it.
    ExportRequest q;
    q.format = ExportFormat::Report;
    q.out = dir + "/editor-report.html";
    run_export_of(q);
    INFO(ex.error());
    REQUIRE(ex.error().empty());
    const auto frames = app->range_frames();
    const std::string range = std::to_string(frames.front() + 1) + ":" + std::to_string(frames.back() + 1);
    auto r = testutil::run({testutil::exe(), "report", kPinch, "--out", dir + "/cli-report.html", "--quiet", "--hand",
                            "right", "--range", range});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    CHECK(bytes(q.out).find("data:image/png;base64,") != std::string::npos);
    CHECK(bytes(q.out) == bytes(dir + "/cli-report.html"));
    // Comparison of the take with itself: the command line's figures.
    q.format = ExportFormat::Compare;
    q.out = dir + "/editor-compare";
    q.compare_ref = kPinch;
    run_export_of(q);
    REQUIRE(ex.error().empty());
    r = testutil::run({testutil::exe(), "compare", kPinch, kPinch, "--joint", "RightHandIndex3", "--out",
                       dir + "/cli-compare", "--quiet"});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    CHECK(bytes(q.out + "/compare.json") == bytes(dir + "/cli-compare/compare.json"));
    // A failing command's own error line is shown; nothing is written.
    q.out = dir + "/editor-compare-bad";
    q.compare_ref = dir + "/missing.csv";
    run_export_of(q);
    CHECK(ex.error().find("missing.csv") != std::string::npos);
    CHECK(!fs::exists(q.out));
    q.compare_ref.clear();
    run_export_of(q);
    CHECK(ex.error().find("no reference") != std::string::npos);
}

TEST_CASE("ui export: a PNG snapshot of the viewport at a chosen size") {
    const std::string dir = testutil::scratch_dir("ui_curves_png");
    auto app = curves_editor();
    run_frames(*app, 2);
    ExportRequest q;
    q.format = ExportFormat::Png;
    q.out = dir + "/shot.png";
    q.png_width = 640;
    q.png_height = 360;
    ExportPanel& ex = app->export_panel();
    REQUIRE(ex.start(app->angles_shared(), q,
                     [&](int w, int h) { return app->viewport().snapshot(app->transport().frame(), w, h); }));
    ex.wait();
    REQUIRE(ex.error().empty());
    const render::Image img = render::read_png(q.out);
    CHECK(img.width == 640);
    CHECK(img.height == 360);
    long coloured = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const auto* p = img.pixel(x, y);
            if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60) ++coloured;
        }
    CHECK(coloured > 1000);  // the hand's coloured fingers
    run_frames(*app, 2);     // the editor draws on after the snapshot
}

TEST_CASE("ui curves: the window with curves matches its baseline (1280x720)") {
    auto app = curves_editor();
    app->set_script(InputScript::parse("frame 1\nkey SPACE\n", "shot"));
    run_frames(*app, 61);
    REQUIRE(app->frame(true));
    const render::Image& img = app->last_capture();
    REQUIRE(img.width == 1280);
    auto c = rendertest::check_baseline("ui_curves_720", img);
    INFO(c.message);
    CHECK(c.ok);
    MESSAGE(c.message);
}

namespace {

// Seeks the playhead to a clip position, then presses a key (and lets it go).
void key_at(EditorApp& app, int position, const std::string& key) {
    app.transport().seek_frame(position, app.source());
    play(app, "key " + key + "\nwait 2\n", 3);
}

// An AnyBody file with its "Written by ... from SOURCE" line cut to "from": the
// editor names the recording, the CLI the edit file it was given.
std::string without_source_line(const std::string& text) {
    const std::size_t w = text.find("// Written by rosemotion");
    if (w == std::string::npos) return text;
    const std::size_t from = text.find(" from ", w), eol = text.find('\n', w);
    if (from == std::string::npos || eol == std::string::npos || from > eol) return text;
    return text.substr(0, from + 5) + text.substr(eol);
}

}  // namespace

TEST_CASE(
    "ui curves: after a cut and a new in/out, curves, ROM and exports cover the in/out range on the clip's time axis") {
    const std::string dir = testutil::scratch_dir("ui_curves_inout");
    auto app = curves_editor();
    run_frames(*app, 2);
    const int n = app->source().frames();
    REQUIRE(n > 100);
    AngleModel& m = app->angles();
    CHECK(m.result().track.source_frames.size() == static_cast<std::size_t>(n));  // no in/out yet: the whole clip

    // Cut positions 20..40, then in/out over positions 10..80 (across the cut).
    key_at(*app, 20, "I");
    key_at(*app, 40, "O");
    key_at(*app, 30, "DELETE");
    REQUIRE(app->source().clip().segments() == std::vector<Segment>{{0, 19}, {41, n - 1}});
    key_at(*app, 10, "I");
    key_at(*app, 80, "O");
    const Clip& clip = app->source().clip();
    REQUIRE(clip.in() == 10);
    REQUIRE(clip.out() == 80);
    std::vector<int> expect;
    for (int p = 10; p <= 80; ++p) expect.push_back(clip.source_frame(p));
    CHECK(app->range_frames() == expect);
    CHECK(m.result().track.source_frames == expect);
    REQUIRE(m.solved());
    REQUIRE(m.frames() > 60);

    // Each solved frame sits at its clip position's time (the timeline's axis):
    // source frame 41 plays at position 20, just after position 19.
    const auto& solved = m.result().track.source_frames;
    for (int f = 0; f < m.frames(); ++f) {
        const int sf = solved[static_cast<std::size_t>(f)];
        CHECK(m.time_s(f) == doctest::Approx(app->source().time_s(clip.position_of(sf))).epsilon(1e-12));
        if (f) CHECK(m.time_s(f) > m.time_s(f - 1));
    }
    const auto at41 = std::find(solved.begin(), solved.end(), 41);
    REQUIRE(at41 != solved.end());
    CHECK(m.time_s(static_cast<int>(at41 - solved.begin())) == doctest::Approx(app->source().time_s(20)));
    CHECK(m.time_s(0) >= app->source().time_s(10) - 1e-9);
    CHECK(m.time_s(m.frames() - 1) <= app->source().time_s(80) + 1e-9);
    // The plot draws the solved range where the timeline draws its frames.
    run_frames(*app, 2);
    const TimelineGeometry g = app->timeline();
    CHECK(app->curves().plot().x == doctest::Approx(g.x0));
    CHECK(app->curves().plot().x + app->curves().plot().w == doctest::Approx(g.x1));

    // Undo back to the in/out before the cut... and redo: the solve follows.
    play(*app, "key ctrl+z\nwait 2\nkey ctrl+z\nwait 2\n", 6);
    CHECK(m.result().track.source_frames.size() == static_cast<std::size_t>(n - 21));  // after the cut, in/out cleared
    play(*app, "key ctrl+shift+z\nwait 2\nkey ctrl+shift+z\nwait 2\n", 6);
    CHECK(m.result().track.source_frames == expect);

    // Exports of the range equal `rosemotion convert` of the saved edit.
    const std::string edit = dir + "/pinch.rmedit";
    REQUIRE(app->save_edit(edit));
    ExportPanel& ex = app->export_panel();
    struct Case {
        ExportFormat format;
        std::string name;
        ReferenceMode reference;
    };
    for (const Case& c : {Case{ExportFormat::Bvh, "range.bvh", ReferenceMode::FirstFrame},
                          Case{ExportFormat::Csv, "range.csv", ReferenceMode::FirstFrame},
                          Case{ExportFormat::AnyBody, "anybody", ReferenceMode::AnyBodyHorizontal}}) {
        ExportRequest q;
        q.format = c.format;
        q.out = dir + "/editor-" + c.name;
        q.options.reference = c.reference;
        q.source_frames = app->range_frames();
        app->fill_export_clip(q);  // as the Export button does
        REQUIRE(ex.start(app->angles_shared(), q));
        while (ex.running()) REQUIRE(app->frame());
        ex.wait();
        INFO(ex.error());
        REQUIRE(ex.error().empty());
        std::vector<std::string> argv = {testutil::exe(), "convert", edit, dir + "/cli-" + c.name};
        if (c.format == ExportFormat::AnyBody) argv.insert(argv.end(), {"--to", "anybody"});
        auto r = testutil::run(argv);
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        if (c.format != ExportFormat::AnyBody) {
            CHECK(bytes(q.out) == bytes(dir + "/cli-" + c.name));
            continue;
        }
        const auto files = testutil::list_dir(dir + "/cli-anybody", ".any");
        REQUIRE(files.size() == 9);
        for (const std::string& path : files) {
            const std::string f = fs::path(path).filename().string();
            CHECK(without_source_line(bytes(dir + "/editor-anybody/" + f)) == without_source_line(bytes(path)));
        }
    }
    // The range-of-motion table is the min/max of the CLI's CSV of the range.
    const CsvAngles cli = [&] {
        // The CLI's default arm rule, as the curves: the wrist and elbow of
        // frames without arm data are empty cells (gaps in the curves).
        auto r = testutil::run({testutil::exe(), "convert", edit, dir + "/rom.csv"});
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        return read_cli_csv(dir + "/rom.csv");
    }();
    check_equal_to_cli(m, cli);
    for (const RomRow& r : m.rom(app->curves().curves)) {
        double lo = 1e300, hi = -1e300;
        for (const auto& v : cli.at(m.node_name(r.key.node)))
            if (!std::isnan(v[static_cast<std::size_t>(r.key.axis)]))
                lo = std::min(lo, v[static_cast<std::size_t>(r.key.axis)]),
                hi = std::max(hi, v[static_cast<std::size_t>(r.key.axis)]);
        if (lo > hi) {  // never measured in the range
            CHECK(std::isnan(r.min));
            continue;
        }
        CHECK(r.min == doctest::Approx(lo).epsilon(1e-9));
        CHECK(r.max == doctest::Approx(hi).epsilon(1e-9));
    }

    // The look: curves only inside in/out, the cut marked, the rest dimmed.
    app->transport().seek_frame(45, app->source());
    run_frames(*app, 2);
    REQUIRE(app->frame(true));
    auto c = rendertest::check_baseline("ui_curves_inout_720", app->last_capture());
    INFO(c.message);
    CHECK(c.ok);
    MESSAGE(c.message);
}

TEST_CASE(
    "ui export: with the signal options the panel's files equal rosemotion convert --resample --filter --max-gap") {
    const std::string dir = testutil::scratch_dir("ui_export_signals");
    auto app = curves_editor();
    run_frames(*app, 2);
    ExportPanel& ex = app->export_panel();
    auto export_of = [&](ExportFormat format, const std::string& out, const SignalForm& form,
                         ReferenceMode reference = ReferenceMode::FirstFrame) {
        ExportRequest q;
        q.format = format;
        q.out = out;
        q.options.reference = reference;
        q.source_frames = app->range_frames();
        app->fill_export_clip(q);  // as the Export button does
        q.signals = form.options();
        REQUIRE(q.signals.has_value());
        REQUIRE(ex.start(app->angles_shared(), q));
        while (ex.running()) REQUIRE(app->frame());  // the UI keeps drawing
        ex.wait();
    };
    auto cli = [&](std::vector<std::string> args) {
        std::vector<std::string> argv = {testutil::exe(), "convert"};
        argv.insert(argv.end(), args.begin(), args.end());
        auto r = testutil::run(argv);
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    };
    SignalForm filtered;  // --filter butterworth:6 (order 4), the default 200 ms gap filling
    filtered.on = true;
    filtered.filter = 1;
    filtered.cutoff_hz = 6;
    SignalForm resampled;  // --resample 100 --filter butterworth:auto:2 --max-gap 50
    resampled.on = true;
    resampled.resample_hz = 100;
    resampled.filter = 2;
    resampled.order = 2;
    resampled.max_gap_ms = 50;
    const std::vector<std::string> filtered_args{"--filter", "butterworth:6:4", "--max-gap", "200"},
        resampled_args{"--resample", "100", "--filter", "butterworth:auto:2", "--max-gap", "50"};

    // The whole recording.
    export_of(ExportFormat::Csv, dir + "/editor.csv", filtered);
    REQUIRE_MESSAGE(ex.error().empty(), ex.error());
    std::vector<std::string> a{kPinch, dir + "/cli.csv"};
    a.insert(a.end(), filtered_args.begin(), filtered_args.end());
    cli(a);
    CHECK(bytes(dir + "/editor.csv") == bytes(dir + "/cli.csv"));
    cli({kPinch, dir + "/raw.csv"});
    CHECK(bytes(dir + "/raw.csv") != bytes(dir + "/cli.csv"));  // the options did something

    export_of(ExportFormat::Bvh, dir + "/editor.bvh", resampled);
    REQUIRE_MESSAGE(ex.error().empty(), ex.error());
    a = {kPinch, dir + "/cli.bvh"};
    a.insert(a.end(), resampled_args.begin(), resampled_args.end());
    cli(a);
    CHECK(bytes(dir + "/editor.bvh") == bytes(dir + "/cli.bvh"));
    CHECK(bytes(dir + "/editor.bvh").find("Frame Time: 0.01") != std::string::npos);  // 100 Hz

    export_of(ExportFormat::AnyBody, dir + "/editor-anybody", filtered, ReferenceMode::AnyBodyHorizontal);
    REQUIRE_MESSAGE(ex.error().empty(), ex.error());
    a = {kPinch, dir + "/cli-anybody", "--to", "anybody"};
    a.insert(a.end(), filtered_args.begin(), filtered_args.end());
    cli(a);
    const auto files = testutil::list_dir(dir + "/cli-anybody", ".any");
    REQUIRE(files.size() == 9);
    for (const std::string& path : files) {
        const std::string f = fs::path(path).filename().string();
        CHECK(bytes(dir + "/editor-anybody/" + f) == bytes(path));
    }

    // A clip with a cut and an in/out range: the saved edit on the command line.
    key_at(*app, 20, "I");
    key_at(*app, 40, "O");
    key_at(*app, 30, "DELETE");
    key_at(*app, 10, "I");
    key_at(*app, 80, "O");
    const std::string edit = dir + "/pinch.rmedit";
    REQUIRE(app->save_edit(edit));
    export_of(ExportFormat::Csv, dir + "/editor-edit.csv", resampled);
    REQUIRE_MESSAGE(ex.error().empty(), ex.error());
    a = {edit, dir + "/cli-edit.csv"};
    a.insert(a.end(), resampled_args.begin(), resampled_args.end());
    cli(a);
    CHECK(bytes(dir + "/editor-edit.csv") == bytes(dir + "/cli-edit.csv"));

    // Bad options: the command line's messages, nothing written.
    SignalForm bad = filtered;
    bad.resample_hz = -1;
    CHECK_THROWS_AS(bad.options(), std::invalid_argument);
    SignalForm nyquist = filtered;
    nyquist.cutoff_hz = 40;  // the median rate is ~56 Hz
    export_of(ExportFormat::Csv, dir + "/nyquist.csv", nyquist);
    CHECK(ex.error().find("Nyquist") != std::string::npos);
    CHECK(!fs::exists(dir + "/nyquist.csv"));
    SignalForm off;
    CHECK(!off.options().has_value());
}

TEST_CASE("ui curves: Filtered draws the conditioned clip's curves over the raw ones, equal to convert --filter") {
    const std::string dir = testutil::scratch_dir("ui_curves_filtered");
    auto app = curves_editor();
    run_frames(*app, 3);
    auto cli_filtered = [&](const std::string& in, const std::string& name, std::vector<std::string> more = {}) {
        const std::string out = dir + "/" + name + ".csv";
        std::vector<std::string> argv{testutil::exe(), "convert",         in,          out,
                                      "--filter",      "butterworth:6:4", "--max-gap", "200"};
        argv.insert(argv.end(), more.begin(), more.end());
        auto r = testutil::run(argv);
        REQUIRE_MESSAGE(r.exit_code == 0, r.err);
        return read_cli_csv(out);
    };
    auto filtered = [&]() -> const AngleModel& {
        app->conditioned_angles().wait();
        run_frames(*app, 2);
        INFO(app->conditioned_angles().error());
        REQUIRE(app->conditioned_angles().model());
        return *app->conditioned_angles().model();
    };
    // The toolbar's checkbox: with no filter chosen in the (export's) signal
    // options it picks Butterworth at their cutoff, 6 Hz, order 4.
    const auto t = app->curves().filtered_toggle();
    REQUIRE(t.w > 0);
    play(*app, "click left " + at(t.x + t.h / 2, t.y + t.h / 2) + "\nwait 2\n", 4);
    REQUIRE(app->curves().show_filtered);
    CHECK(app->export_panel().signal_form.filter == 1);
    CHECK(!app->export_panel().signal_form.on);  // the export's own switch is untouched
    {
        const AngleModel& fm = filtered();
        check_equal_to_cli(fm, cli_filtered(kPinch, "whole"));
        check_equal_to_cli(app->angles(), cli_csv("first-frame", dir));  // the raw curves stay
        CHECK(app->conditioned_angles().summary().find("Butterworth 6 Hz, order 4") != std::string::npos);
        // Smoother than the raw curve: the mean squared second difference
        // of the index's flexion is smaller.
        auto roughness = [](const AngleModel& m) {
            const CurveKey k{CurvesPanel::node_named("HandIndex2"), 0};
            double s = 0;
            for (int f = 2; f < m.frames(); ++f) {
                const double d = m.value(f, k) - 2 * m.value(f - 1, k) + m.value(f - 2, k);
                s += d * d;
            }
            return s / (m.frames() - 2);
        };
        MESSAGE("index flexion roughness: raw " << roughness(app->angles()) << ", filtered " << roughness(fm));
        CHECK(roughness(fm) < 0.5 * roughness(app->angles()));
    }
    // The picture: filtered solid, raw dimmed, both values in the legend.
    play(*app, "mouse 640 200\nwait 2\n", 3);  // no tooltip
    app->transport().seek_frame(app->source().frames() / 2, app->source());
    REQUIRE(app->frame(true));
    auto c = rendertest::check_baseline("ui_curves_filtered_720", app->last_capture());
    INFO(c.message);
    CHECK(c.ok);

    // The reference switch re-conditions and re-solves.
    app->angles().set_reference(ReferenceMode::AnyBodyHorizontal);
    app->angles().wait();
    run_frames(*app, 1);
    {
        const AngleModel& fm = filtered();
        CHECK(fm.options().reference == ReferenceMode::AnyBodyHorizontal);
        check_equal_to_cli(fm, cli_filtered(kPinch, "horizontal", {"--reference", "anybody-horizontal"}));
    }
    app->angles().set_reference(ReferenceMode::FirstFrame);
    app->angles().wait();

    // A cut before a new in/out range: the saved edit on the command line.
    key_at(*app, 20, "I");
    key_at(*app, 40, "O");
    key_at(*app, 30, "DELETE");
    key_at(*app, 50, "I");
    key_at(*app, 120, "O");
    app->angles().wait();
    run_frames(*app, 1);
    const std::string edit = dir + "/pinch.rmedit";
    REQUIRE(app->save_edit(edit));
    {
        const AngleModel& fm = filtered();
        check_equal_to_cli(fm, cli_filtered(edit, "edit"));
        // On the clip's time axis: within the in/out range, increasing.
        const double in_s = app->source().time_s(app->source().clip().in()),
                     out_s = app->source().time_s(app->source().clip().out());
        for (int f = 0; f < fm.frames(); ++f) {
            CHECK(fm.time_s(f) >= in_s - 0.02);
            CHECK(fm.time_s(f) <= out_s + 0.02);
            if (f > 0) CHECK(fm.time_s(f) > fm.time_s(f - 1));
        }
    }
    // An in/out range across the cut: no filtered frame is placed inside it
    // (the conditioned take fills the cut's stretch of time, which has no
    // place on the clip's axis), the rest follow the clip's time.
    key_at(*app, 5, "I");
    key_at(*app, 60, "O");
    app->angles().wait();
    run_frames(*app, 1);
    {
        const AngleModel& fm = filtered();
        const AngleModel& raw = app->angles();
        REQUIRE(raw.frames() > 0);
        for (int f = 1; f < fm.frames(); ++f) CHECK(fm.time_s(f) - fm.time_s(f - 1) < 0.05);
        // The last resampled frame lies within one frame interval (~18 ms) of the out frame.
        CHECK(std::abs(fm.time_s(fm.frames() - 1) - raw.time_s(raw.frames() - 1)) < 0.018);
    }

    // A cutoff at or above Nyquist: the command line's message in the
    // toolbar, the raw curves stay.
    app->export_panel().signal_form.cutoff_hz = 40;  // the median rate is ~56 Hz
    run_frames(*app, 1);
    app->conditioned_angles().wait();
    run_frames(*app, 1);
    CHECK(app->conditioned_angles().error().find("Nyquist") != std::string::npos);
    CHECK(!app->conditioned_angles().model());
    CHECK(app->angles().solved());
    // Off: forgotten.
    app->curves().show_filtered = false;
    run_frames(*app, 1);
    CHECK(!app->conditioned_angles().model());
    CHECK(app->conditioned_angles().error().empty());
}
