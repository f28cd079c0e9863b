// `rosemotion report`: one self-contained HTML page about a take
// (docs/report.md 1): what it is, tracking quality, a contact sheet,
// snapshots, joint-angle plots per finger, the range-of-motion table, and
// optionally AnyBody output series and a comparison with a reference.
// Drawn headless: snapshots and the contact sheet with the renderer on
// OSMesa (render/headless.hpp), plots by report/plot.hpp.
#pragma once

#include "model/hand.hpp"

#include <optional>
#include <string>
#include <vector>

namespace rosemotion::report {

struct ReportOptions {
    std::string input;  ///< take, Leap recording or edit (its current clip's in/out range)
    /// Frames shown, 1-based inclusive over the input's frames (an edit: its
    /// in/out range); 0: from the start / to the end. Angles are measured
    /// from the take's first accepted frame, as `convert` measures them.
    int first = 0, last = 0;
    std::vector<int> snapshots;               ///< 1-based frames; empty: start, middle, end, largest flexion
    std::optional<HandType> hand;             ///< default: right when the range has it, else left
    std::string anybody;                      ///< AnyBody results file (anybody/anybody_results.hpp); empty: none
    std::vector<std::string> anybody_series;  ///< model paths; empty: the time series it holds (up to 6)
    std::string compare_ref;                  ///< reference for a comparison (report/compare.hpp); empty: none
    std::string compare_joint = "RightHandIndex3";
    int compare_axis = 0;
    std::optional<double> compare_offset_s;
    int sheet_columns = 4, sheet_rows = 3;
};

/// Seconds spent per stage (the bench prints them).
struct ReportTimings {
    double load_s = 0, solve_s = 0, render_s = 0, plots_s = 0, html_s = 0;
};

struct Report {
    std::string html;
    int frames = 0;    ///< frames in the range
    int accepted = 0;  ///< frames with the hand (solved)
    int images = 0;    ///< embedded pictures
    ReportTimings timing;
    std::vector<std::string> notes;  ///< what the reader should know (also in the page)
};

/// Builds the page. Throws InputError for bad input (naming the file: an
/// input without the hand, a BVH, a snapshot frame out of range, a bad
/// AnyBody or reference file) and std::runtime_error when OSMesa is missing.
Report build_report(const ReportOptions& options);

}  // namespace rosemotion::report
