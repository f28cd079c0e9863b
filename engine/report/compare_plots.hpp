// The plots and files of `rosemotion compare` (docs/report.md 3.5): both
// curves over time (as the paper's figure 11) and the Bland-Altman plot.
#pragma once

#include "report/compare.hpp"
#include "report/plot.hpp"

#include <string>

namespace rosemotion::report {

/// Ours and the reference (shifted by the offset) over OURS time: seconds, degrees.
Plot curves_plot(const CompareResult& r, const AngleSeries& ours, const AngleSeries& ref);
/// Difference (ours - ref) against the mean of the two, with the bias and
/// the limits of agreement as rules.
Plot bland_altman_plot(const CompareResult& r);

/// Writes DIR/compare.txt, compare.json, aligned.csv (t_s,ours_deg,ref_deg),
/// curves.svg, curves.png, bland_altman.svg and bland_altman.png, all or
/// nothing (write_files_atomic), creating DIR when missing. Returns the
/// paths written.
std::vector<std::string> write_compare_dir(const std::string& dir, const CompareResult& r, const AngleSeries& ours,
                                           const AngleSeries& ref);

}  // namespace rosemotion::report
