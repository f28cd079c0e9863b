// Comparing our joint angle with another system's measurement of the same
// movement (docs/report.md 3): reading the reference (a Tracker data table,
// a plain time,angle CSV, or anything `load_angle_series` reads), putting
// both on common times, finding the time offset by cross-correlation, and
// the agreement figures (bias, RMSE, Bland-Altman limits).
//
// Units: seconds and degrees throughout. Offset convention: a reference
// sample at reference time t belongs to OURS time t + offset_s.
#pragma once

#include "solve/angles.hpp"

#include <optional>
#include <string>
#include <vector>

namespace rosemotion::report {

/// A time series of one angle, times strictly increasing.
struct AngleSeries {
    std::string label;   ///< what it is, for legends ("RightHandIndex3 flexion (-X)")
    std::string source;  ///< the file it came from
    std::vector<double> t_s, deg;
    int skipped_rows = 0;  ///< rows of a table without a value (a point not marked)
    int size() const { return static_cast<int>(t_s.size()); }
};

/// How a reference file is read (which_reference_table).
enum class TableKind { Tracker, TimeAngle, None };

/// Tells a Tracker table or a plain time,angle CSV apart from other files by
/// the text: a Tracker table has a column header whose first cell is "t"
/// followed by at least six x/y columns; a time,angle CSV has two (or more)
/// numeric columns. Returns None for takes, recordings, BVH and our own
/// angle CSV (header frame,time_s,joint,...).
TableKind sniff_table(const std::string& text);

/// Reads a Tracker data table (docs/report.md 3.1): title lines, then the
/// column header `t, x, y, x, y, x, y` (three points A, B, C; tab, comma or
/// semicolon separated), then one row per video frame. The angle is the
/// flexion at B: 180 - the angle between B->A and B->C, degrees (0 for a
/// straight finger). Rows with an empty cell are skipped (counted).
/// Throws InputError naming `name` and the line for anything else.
AngleSeries parse_tracker_table(const std::string& text, const std::string& name);

/// Reads a plain CSV of time (s) and angle (degrees) in its first two
/// columns, an optional header line and `#` comments (goniometer, Kinovea).
/// Throws InputError naming `name`, the line and the column.
AngleSeries parse_time_angle_csv(const std::string& text, const std::string& name);

/// Reads one joint's angle about one axis from a take, Leap recording, BVH,
/// edit or our own angle CSV (`rosemotion convert ... .csv`), or, when the
/// text says so, a Tracker table or a time,angle CSV (joint and axis then
/// unused). `joint` is a full node name (RightHandIndex3) or a short one
/// (Index3, taken for the hand solved); `axis` 0, 1, 2 for X, Y, Z.
/// With `flexion` the value is negated where flexion is the negative X
/// angle (fingers and the wrist, docs/anyscript.md), so that both hands
/// read bending as positive like a goniometer. Throws InputError naming the
/// file (unknown joint: with the names it has).
AngleSeries load_angle_series(const std::string& path, const std::string& joint, int axis, bool flexion);

/// One joint and axis of an angle table (full or short joint name; axis 0,
/// 1, 2), flexion-signed as load_angle_series does; frames whose wrist and
/// elbow are not measured are skipped for those joints. Throws InputError
/// naming `source` for an unknown joint (with the names there are).
AngleSeries angle_series_of(const JointAngles& angles, const std::string& source, const std::string& joint, int axis,
                            bool flexion);

struct CompareOptions {
    std::optional<double> offset_s;  ///< given: no search
    double max_offset_s = 0;         ///< search |offset| up to this; 0: any offset leaving half the shorter series
    /// Common times every step_s seconds; 0: the sample times of the coarser
    /// series (larger median frame interval), the finer one interpolated.
    /// (The offset search always uses the finer interval.)
    double step_s = 0;
};

/// The agreement figures over the common times (differences d = ours - ref).
struct CompareResult {
    double offset_s = 0;
    bool offset_searched = false;
    double offset_correlation = 0;      ///< Pearson r of the two at the chosen offset (the search's peak)
    std::vector<double> other_peaks_s;  ///< offsets correlating about as well (a repeated movement)
    double step_s = 0;
    int samples = 0;                             ///< common times with both values
    double t_first_s = 0, t_last_s = 0;          ///< the overlap, OURS time
    double bias_deg = 0;                         ///< mean d
    double sd_deg = 0;                           ///< standard deviation of d (n - 1)
    double rmse_deg = 0;                         ///< sqrt(mean d^2)
    double max_abs_diff_deg = 0;                 ///< largest |d|
    double max_diff_t_s = 0;                     ///< where (OURS time)
    double correlation = 0;                      ///< Pearson r of ours and ref
    double loa_low_deg = 0, loa_high_deg = 0;    ///< bias -/+ 1.96 sd
    std::vector<double> t_s, ours_deg, ref_deg;  ///< the common samples (NaN-free)
};

/// Puts both on common times (CompareOptions::step_s; linear interpolation,
/// no value across a gap of more than 2.5 median frame intervals), finds the offset by
/// cross-correlation unless given (coarse search over every allowed lag,
/// of the peaks within 0.002 of the best the one nearest to 0, refined at
/// the full step, then a parabola through the peak), and
/// computes the figures. Throws std::invalid_argument when the series do
/// not overlap in at least 10 common samples (the message says so).
CompareResult compare_series(const AngleSeries& ours, const AngleSeries& ref, const CompareOptions& options);

/// The figures as text lines (for stdout and compare.txt) and as JSON.
std::string compare_text(const CompareResult& r, const AngleSeries& ours, const AngleSeries& ref);
std::string compare_json(const CompareResult& r, const AngleSeries& ours, const AngleSeries& ref);

}  // namespace rosemotion::report
