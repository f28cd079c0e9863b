// The curves panel: joint-angle curves of chosen joints and axes on the
// timeline's time axis (same x mapping as the timeline, TimelineGeometry),
// with the playhead; pressing or dragging in the plot scrubs. Each pixel
// column draws the min..max of the frames under it (AngleModel::min_max, a
// pyramid), so a 1-hour take draws as fast as a short one; zoomed in far
// enough the samples are joined by lines. A toolbar picks the reference
// (re-solves at once from the TrackCache), the hand, the AnyBody values
// toggle and the curves; the range-of-motion window lists min, max and
// range per curve over the solved frames, copied to the clipboard or saved
// as CSV.
//
// "Filtered" adds the curves of the conditioned clip (resampled, gaps
// filled, zero-lag Butterworth: conditioned_angles.hpp), with the settings
// of its popup, which are those of the export panel's signal options: the
// filtered curves are drawn solid over the raw ones (dimmed), the legend
// gives both values at the playhead, and the range-of-motion table is that
// of the filtered curves.
#pragma once

#include "editor/angle_model.hpp"
#include "editor/conditioned_angles.hpp"
#include "editor/damage.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"

#include <imgui.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace rosemotion::editor {

/// A "Joints..." button and its popup of checkboxes (every node but the
/// nubs, X/Y/Z) that add curves to or remove them from `curves`; true when
/// they changed. Shared by the curves panel and the capture panel's live curves.
bool curve_picker(const char* popup_id, std::vector<CurveKey>& curves, HandType side);

class CurvesPanel {
public:
    CurvesPanel();
    /// The curves shown (node, axis), in legend order.
    std::vector<CurveKey> curves;
    bool rom_open = false;
    /// The conditioned (filtered) curves are shown over the raw ones.
    bool show_filtered = false;
    /// Their conditioning: the export panel's signal options (the editor
    /// points this at them, so what is shown is what the export writes;
    /// their `on` switch is the export's alone). Switching the curves on
    /// with no filter chosen picks Butterworth at the form's cutoff.
    SignalForm* filter_form = &own_form_;

    /// Draws the panel into rect `r` (window pixels) as an ImGui window. The
    /// plot spans x0..x1 of `g` (the timeline's last geometry). Scrubbing
    /// seeks `transport`; a reference or hand change re-solves the model
    /// over its current source frames. `in_s`..`out_s` is the in/out range
    /// on the time axis (what the model solved); outside it the plot is dimmed.
    /// `cuts_s`: the clip's cut points on the time axis (drawn as on the
    /// timeline; curves are not joined across them).
    /// `conditioned`: the filtered curves' state (drawn when show_filtered
    /// and a result exists; its error or progress shown in the toolbar).
    void draw(const LayoutRects::Rect& r, AngleModel* model, const MotionSource& source, Transport& transport,
              const TimelineGeometry& g, double in_s, double out_s, const std::vector<double>& cuts_s = {},
              const ConditionedAngles* conditioned = nullptr);
    /// The range-of-motion window (when rom_open) of `model`; `what` says
    /// which curves they are ("" raw, else e.g. "filtered: Butterworth 6 Hz").
    void draw_rom(const AngleModel* model, const std::string& what = {});
    /// Where the plot was drawn in the last frame (window pixels).
    LayoutRects::Rect plot() const { return plot_; }
    /// The value range of the plot's y axis in the last frame (degrees).
    double y_min() const { return y0_; }
    double y_max() const { return y1_; }
    bool scrubbing() const { return scrubbing_; }
    /// The plot was drawn as last frame (a long take's new solve is under way).
    bool kept() const { return frozen_; }
    /// The reference combo in the last frame, and where item i of its
    /// opened list is centred (y, window pixels): scripted tests click there.
    LayoutRects::Rect reference_combo() const { return ref_combo_; }
    /// The "Filtered" checkbox in the last frame (scripted tests click it).
    LayoutRects::Rect filtered_toggle() const { return filtered_toggle_; }
    float reference_item_y(int i) const {
        return ref_combo_.y + ref_combo_.h + item_pad_ + (static_cast<float>(i) + 0.5f) * item_h_;
    }
    /// Times the per-column envelope was computed (tests: playing and
    /// scrubbing reuse it; zoom, pan, an edit or a new solve recompute it).
    long envelope_builds() const { return envelope_builds_; }
    /// Legend text of a curve, e.g. "Index 2 · X".
    static std::string label(const AngleModel& model, CurveKey k);
    /// The node whose name (for the right hand) ends in `suffix` (e.g. "HandIndex2"); -1 if none.
    static int node_named(const std::string& suffix);

private:
    void draw_toolbar(AngleModel* model);
    void draw_filter_popup();
    void draw_plot(AngleModel& model, const AngleModel* filtered, const MotionSource& source, Transport& transport,
                   const TimelineGeometry& g, double in_s, double out_s);
    // The min..max of each curve per pixel column of the plot (NaN: no
    // measured frame there), kept while the model, curves, x axis and cuts
    // stay the same, so playing and scrubbing do not recompute it.
    struct Envelope {
        long generation = -1;
        float x0 = 0, x1 = 0;
        double t0 = 0, t1 = 0, gap_s = 0;
        std::vector<CurveKey> curves;
        std::vector<double> cuts;
        double lo = 0, hi = 0;                 // y range of all curves over the whole solve
        std::vector<std::vector<float>> a, b;  // per curve, per column
    };
    void update_envelope(Envelope& env, const AngleModel& m, const TimelineGeometry& g, double gap_s);
    /// `alpha`: of the curve colours (the raw curves are dimmed under filtered ones).
    void draw_curve_lines(ImDrawList* dl, const AngleModel& m, const Envelope& env, const TimelineGeometry& g,
                          double gap_s, float top, float bottom, unsigned alpha, float thickness);
    bool joined(const AngleModel& m, int f, double gap_s) const;
    Envelope env_, env_filtered_;
    long envelope_builds_ = 0;
    int best_corner(const AngleModel& m, const TimelineGeometry& g, float w, float h, float top, float bottom) const;
    std::array<long, 4> legend_key_{-1, 0, 0, 0};
    int legend_corner_ = 0;  // of the legend box: 0 top right, 1 top left, 2 bottom right, 3 bottom left
    std::vector<double> cuts_s_;
    LayoutRects::Rect plot_, ref_combo_, filtered_toggle_;
    float item_pad_ = 0, item_h_ = 0;
    double y0_ = -90, y1_ = 90;
    bool scrubbing_ = false;
    SignalForm own_form_;
    // The plot as last drawn (long takes), drawn again while a new solve
    // runs: all but the playhead (kept_), then the legend.
    DrawListSnapshot kept_, kept_legend_;
    std::array<float, 4> kept_key_{};
    std::array<double, 8> kept_drawn_{};  // what kept_ shows (curves_panel.cpp)
    std::vector<CurveKey> kept_curves_;
    bool frozen_ = false;
    double frozen_t0_ = 0, frozen_t1_ = 0;
    std::string legend_note_;  // the filtered curves' state, the legend's first line ("" none)
    ImU32 legend_note_colour_ = 0;
    char rom_path_[1024] = "rom.csv";
    std::string rom_message_;
};

}  // namespace rosemotion::editor
