// The editor: one ImGui context, the renderer, the opened take and the UI
// (menu bar, 3D viewport, side panel, transport bar, timeline, status bar),
// run by a host (editor_host.hpp) one UI frame at a time. The ui tests drive
// it headless through frame() and read the model back.
#pragma once

#include "editor/clip_source.hpp"
#include "editor/editor_host.hpp"
#include "editor/input_script.hpp"
#include "editor/motion_source.hpp"
#include "editor/transport.hpp"
#include "editor/viewport.hpp"

#include "edit/edit_file.hpp"
#include "edit/session.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct ImGuiContext;
struct ImDrawList;

namespace rosemotion::editor {

class AngleModel;
class ConditionedAngles;
class AnyBodyPanel;
class CapturePanel;
class CurvesPanel;
class ExportPanel;
struct ExportRequest;
class FileBrowser;
struct PictureFns;

/// Where the timeline maps time to pixels (window pixels, top-left origin),
/// as drawn in the last frame. The visible range t0..t1 is the whole take
/// until the wheel zooms it (Ctrl: finer steps) or a middle drag pans it.
struct TimelineGeometry {
    float x0 = 0, x1 = 1, y0 = 0, y1 = 1;  ///< the strip's rectangle (ruler and lanes)
    double t0 = 0, t1 = 1;                 ///< seconds at x0 and x1
    double time_at(float x) const { return t0 + (t1 - t0) * (x - x0) / (x1 - x0); }
    float x_of(double t) const { return x0 + static_cast<float>((t - t0) / (t1 - t0)) * (x1 - x0); }
};

/// The rectangles of the layout in the last frame (window pixels).
struct LayoutRects {
    struct Rect {
        float x = 0, y = 0, w = 0, h = 0;
    };
    Rect menu, viewport, side, transport, timeline, status;
};

struct EditorSettings {
    /// imgui.ini; empty: none is read or written (headless runs).
    std::string ini_path;
    /// The editor's settings file (JSON: recent files and folders), in
    /// config_dir() for the window; empty: nothing is read or written.
    std::string settings_path;
};

/// What the settings file keeps between sessions (newest first, at most 10 each).
struct EditorPrefs {
    std::vector<std::string> recent_files;   ///< absolute paths of opened files
    std::vector<std::string> recent_places;  ///< their folders
    std::string capture_folder;              ///< where the capture panel's dated takes go ("": config_dir()/takes)
    std::string anybody_main;                ///< the AnyBody panel's main .any file
    std::string anybody_con;                 ///< the AnyBody panel's AnyBodyCon path ("": found as the CLI finds it)
    std::string problem;                     ///< why the file could not be read ("" when fine)
};
/// Reads the settings file; a missing one gives empty lists, a bad one
/// empty lists and `problem` (never throws: settings never stop the editor).
EditorPrefs load_prefs(const std::string& path);
/// Writes it atomically (throws std::runtime_error naming the file).
void save_prefs(const std::string& path, const EditorPrefs& prefs);

/// The readout of the joint picked in the viewport (EditorApp::joint_readout).
struct JointReadout {
    std::string name;      ///< "" when no joint is picked
    bool present = false;  ///< the joint is in this frame
    Vec3 position;         ///< scene units (mm for hands)
    bool has_angles = false;
    std::array<double, 3> angles_deg{};  ///< X, Y, Z in the curves' reference (AnyBody values when that toggle is on)
    std::string why_no_angles;
    double confidence = 0;  ///< the frame's tracking confidence (0..1)
};

/// What the timeline's lanes draw, per clip position, gathered once per
/// edit (a 1-hour take has 432,000 positions; the lanes then read flat
/// arrays instead of asking the clip every UI frame).
struct TimelineLanes {
    std::vector<double> time_s;
    std::vector<float> confidence;  ///< 0 where no hand is tracked
    std::vector<int> run_starts;    ///< positions where presence changes (first: 0)
    std::vector<unsigned char> run_present;
    double tracked_percent = 0;  ///< of the clip's positions with a hand
};

class EditorApp {
public:
    /// The host's context must be current. Opens `file` (a recording, take,
    /// BVH or edit .rmedit); when it cannot be read the bundled recording
    /// opens instead and the window shows the error (file and line). Creates
    /// the ImGui context and the renderer. Throws when neither opens.
    EditorApp(std::unique_ptr<EditorHost> host, const std::string& file, const EditorSettings& settings = {},
              std::optional<InputScript> script = std::nullopt);
    ~EditorApp();
    EditorApp(const EditorApp&) = delete;
    EditorApp& operator=(const EditorApp&) = delete;

    /// One UI frame: host input (and the script's events for this frame),
    /// playback, the UI, drawing, script screenshots, present. With
    /// `capture` the picture is kept for last_capture(). False once the
    /// window closed, Quit was chosen or the script quit.
    bool frame(bool capture = false);
    /// Opens another file in place of the current one (playhead at its
    /// start, camera framed). On failure the current file stays open, the
    /// error (file and line) is shown in the window and kept in
    /// error_message(); returns false.
    bool open_file(const std::string& path);
    /// Opens `path` as the browser, a drop or the recent list do, at the
    /// start of the next frame: when the edit has unsaved changes the window
    /// asks first (Save, Don't save, Cancel) and the file opens after the answer.
    void request_open(const std::string& path);
    /// Quit / the window's close button: asks first likewise.
    void request_quit();
    /// True while the unsaved-changes question is shown.
    bool prompt_open() const { return pending_ != Pending::None; }
    /// The question's Save, Don't save and Cancel buttons in the last frame (tests click them).
    const std::array<LayoutRects::Rect, 3>& prompt_buttons() const { return prompt_buttons_; }
    /// The Open dialog (File > Open, Ctrl+O).
    FileBrowser& browser() { return *browser_; }
    void open_browser();
    /// The joint picked in the viewport at the playhead's frame.
    JointReadout joint_readout() const;
    /// Where the readout was drawn in the last frame.
    const LayoutRects::Rect& readout_rect() const { return readout_rect_; }
    /// Shows another file as the viewport's ghost (errors go to the window).
    void set_ghost(const std::string& path);
    /// Recent files and places as kept in the settings file.
    const EditorPrefs& prefs() const { return prefs_; }
    /// The error the window shows ("" when none); Enter, Escape or OK dismisses it.
    const std::string& error_message() const { return error_; }

    /// Replaces the script; its frame 0 is the next UI frame.
    void set_script(InputScript script) { player_.emplace(std::move(script), frame_index_); }
    /// Frames run so far (the next frame's index).
    int frame_index() const { return frame_index_; }
    const render::Image& last_capture() const { return capture_; }
    /// Keep the picture of the frame after which the editor quits (Quit, a
    /// script's quit) for last_capture().
    void set_capture_on_quit(bool on) { capture_on_quit_ = on; }

    EditorHost& host() { return *host_; }
    /// What plays: the current clip of the edit, frames = clip positions.
    const ClipSource& source() const { return *source_; }
    /// The edit of the opened file. Change it only through edit() (or call
    /// edited() after changing it), so playback and the view follow.
    EditSession& session() { return edit_file_ ? edit_file_->session() : *session_; }
    const EditSession& session() const { return edit_file_ ? edit_file_->session() : *session_; }
    /// Runs one change of the session (a command, undo, redo, go_to); an
    /// EditError is shown in the status bar instead of thrown. Returns success.
    bool edit(const std::function<void(EditSession&)>& change);
    /// After any change of the session: the clip source, playhead and viewport follow.
    void edited();
    /// Saves the edit (.rmedit, docs/edit-format.md) to `path` (empty: where it
    /// was saved before, else edit_path_for_source()); later commands are
    /// journaled there. Errors are shown in the window; returns success.
    bool save_edit(const std::string& path = {});
    /// Where the edit is saved ("" before the first save).
    std::string edit_path() const { return edit_file_ ? edit_file_->path() : std::string(); }
    /// "<source file>.rmedit" beside the source when that folder is writable,
    /// else in config_dir().
    std::string edit_path_for_source() const;
    /// The last message of an edit ("Cut ...", "Saved ...", an EditError).
    const std::string& edit_message() const { return edit_message_; }
    /// The history panel's rows as drawn in the last frame (entry i = the
    /// state after the first i steps; tests click them), clipped to the
    /// visible part of the list (height 0: scrolled out of view).
    const std::vector<LayoutRects::Rect>& history_rows() const { return history_rows_; }
    Transport& transport() { return transport_; }
    Viewport3D& viewport() { return *viewport_; }
    const TimelineGeometry& timeline() const { return timeline_; }
    const LayoutRects& layout() const { return layout_; }
    bool help_open() const { return help_open_; }
    /// The joint angles of the opened file (curves, ROM table, export);
    /// available() is false for a BVH file.
    AngleModel& angles() { return *angles_; }
    std::shared_ptr<const AngleModel> angles_shared() const { return angles_; }
    CurvesPanel& curves() { return *curves_; }
    /// The filtered curves' conditioning and solve (conditioned_angles.hpp).
    ConditionedAngles& conditioned_angles() { return *conditioned_; }
    ExportPanel& export_panel() { return *export_; }
    /// The live capture panel and the AnyBody panel (issue 12), shown in
    /// the side panel when chosen (side_mode(): 0 inspector, 1 capture, 2 AnyBody).
    CapturePanel& capture() { return *live_capture_; }
    AnyBodyPanel& anybody() { return *anybody_panel_; }
    int& side_mode() { return side_mode_; }
    bool& curves_shown() { return curves_shown_; }
    /// The source frames (0-based, in clip order) that the curves solve, the
    /// range-of-motion table covers and the export writes: the in/out range
    /// of the current clip (Clip::in_out_source_frames; empty for a BVH).
    std::vector<int> range_frames() const;
    /// Sets q.clip_frames (the whole current clip) and q.options.list_in /
    /// list_out (its in/out positions), so an angle export solves as
    /// `rosemotion convert` of the saved edit does. Nothing for a BVH.
    void fill_export_clip(ExportRequest& q) const;
    /// The clip positions of the in/out range (the series and the sheet).
    std::vector<int> range_positions() const;
    /// The series' and sheet's pictures with the viewport's scene and camera.
    PictureFns picture_fns();
    /// Brings the angles in step with the clip (called every frame; done
    /// by frame(), tests call it after changing the session directly).
    void sync_angles();
    /// The script ran to its end (every event applied).
    bool script_finished() const { return !player_ || player_->finished(frame_index_); }
    int script_last_frame() const { return player_ ? player_->last_frame() : -1; }

private:
    void shortcuts();
    void draw_ui(double dt_s);
    float draw_menu_bar();
    void draw_viewport(const LayoutRects::Rect& r);
    void draw_side_panel(const LayoutRects::Rect& r);
    void draw_transport(const LayoutRects::Rect& r);
    void draw_timeline(const LayoutRects::Rect& r);
    // timeline_edit.cpp: in/out, cuts and markers on the timeline; edit keys.
    void draw_edit_overlay(ImDrawList* dl, float ruler_h);
    void edit_handles(float ruler_h);
    void edit_shortcuts();
    void draw_edit_menu();
    void draw_marker_popup();
    // history_panel.cpp
    void draw_history_panel();
    // editor_files.cpp
    struct Loaded {
        std::unique_ptr<MotionSource> file;
        std::shared_ptr<const MotionSourceTimeline> timeline;
        std::unique_ptr<EditFile> edit;  // an opened .rmedit
        std::shared_ptr<AngleModel> angles;
    };
    static Loaded load(const std::string& path);
    void install(Loaded loaded);
    void store_prefs();
    void resolve_pending(bool proceed);
    void draw_unsaved_prompt();
    void draw_file_menu();
    void draw_file_dialogs();
    void open_save_as();
    void draw_save_as();
    void open_take_export();
    void navigate_timeline(double full_s);
    void draw_status(const LayoutRects::Rect& r, double dt_s);
    // viewport_panel.cpp
    void draw_joint_readout(const LayoutRects::Rect& viewport);
    void draw_view_section();
    void draw_help();
    void draw_error();
    void draw_curves(const LayoutRects::Rect& r);
    // live_hooks.cpp: the capture and AnyBody panels in the editor.
    void live_frame();
    bool draw_live_side(const LayoutRects::Rect& r);
    bool draw_live_viewport(const LayoutRects::Rect& r);
    void draw_live_menu();
    float results_height(float top_h) const;
    void draw_results(const LayoutRects::Rect& r);
    void live_shortcuts();

    std::unique_ptr<EditorHost> host_;
    ImGuiContext* imgui_ = nullptr;
    std::string ini_path_, settings_path_, error_;
    EditorPrefs prefs_;
    std::unique_ptr<FileBrowser> browser_;
    enum class Pending { None, Open, Quit } pending_ = Pending::None;
    std::string pending_path_, open_next_;
    std::array<LayoutRects::Rect, 3> prompt_buttons_{};
    bool save_as_open_ = false, browse_for_ghost_ = false;
    LayoutRects::Rect readout_rect_;
    char save_as_buf_[2048] = "";
    std::unique_ptr<render::Renderer> renderer_;
    std::unique_ptr<ClipSource> source_;
    std::shared_ptr<const MotionSourceTimeline> source_timeline_;
    std::unique_ptr<EditSession> session_;  // before the first save
    std::unique_ptr<EditFile> edit_file_;   // after it
    std::string edit_message_;
    int drag_marker_ = -1, popup_marker_ = -1;
    bool gesture_ = false;  // a handle drag is one history step  // marker being dragged / renamed
    char marker_label_[128] = {};
    std::vector<LayoutRects::Rect> history_rows_;
    int shown_done_ = -1, shown_total_ = -1;  // the history list's state when last scrolled
    std::unique_ptr<Viewport3D> viewport_;
    Transport transport_;
    std::optional<ScriptPlayer> player_;
    TimelineGeometry timeline_;
    LayoutRects layout_;
    render::Image capture_;
    int frame_index_ = 0;
    long shown_draws_ = -1;  // the viewport's draws() when the window was last drawn
    bool quit_ = false, help_open_ = false, scrubbing_ = false, capture_on_quit_ = false;
    double view_t0_ = 0, view_t1_ = -1;  // the timeline's visible time range; t1 < 0: the whole take
    double fps_smoothed_ = 0;
    // Gathered again when lanes_dirty_; the arrays keep their capacity
    // between edits (no fresh pages to fault in within the frame of an edit).
    std::unique_ptr<TimelineLanes> lanes_ = std::make_unique<TimelineLanes>();
    bool lanes_dirty_ = true;
    const TimelineLanes& lanes();
    // Per SOURCE frame, gathered when the file opens; a clip's lanes are
    // copied from them segment by segment (flat loops, no virtual calls).
    std::vector<double> file_time_s_;
    std::vector<float> file_confidence_;
    void build_lanes(TimelineLanes& l) const;
    std::shared_ptr<AngleModel> angles_;  // curves_panel.hpp, export_panel.hpp
    std::unique_ptr<CurvesPanel> curves_;
    std::unique_ptr<ConditionedAngles> conditioned_;
    std::unique_ptr<ExportPanel> export_;
    // View > Joint-angle curves: shown when a file with angles opens, until
    // the user toggles them (C, the menu); then their choice stays.
    bool curves_shown_ = false, curves_chosen_ = false;
    std::unique_ptr<CapturePanel> live_capture_;
    std::unique_ptr<AnyBodyPanel> anybody_panel_;
    int side_mode_ = 0;
    bool live_tabs_ = false;  // the side panel's tabs are shown (a live panel was opened)
    struct AnglesKey {        // what the angles were solved for
        std::vector<Segment> segments;
        int in = -1, out = -1, clip = -1;
        bool operator==(const AnglesKey&) const = default;
    } angles_key_;
    // What the filtered curves were conditioned for (empty: none asked).
    struct ConditionKey {
        AnglesKey angles;
        const FrameStore* store = nullptr;
        int reference = -1, hand = -1, filter = 0, order = 0;
        double resample_hz = 0, cutoff_hz = 0, max_gap_ms = 0;
        bool operator==(const ConditionKey&) const = default;
    } condition_key_;
    void sync_conditioned();
    LayoutRects::Rect curves_rect_;
};

/// The bundled real recording the editor opens without a file
/// (assets/pinch-57fps.json.lz, found next to the executable or in the source tree).
std::string bundled_recording();

/// $XDG_CONFIG_HOME/rosemotion (default ~/.config/rosemotion), created when missing.
std::string config_dir();

}  // namespace rosemotion::editor
