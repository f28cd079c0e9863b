// Plots of the reports (docs/report.md 2): line and scatter charts drawn by
// the project, as SVG text and as RGBA images (PNG through render/image.hpp),
// from one layout so that both look the same. The style follows the
// renderer's: its paper background, text colour, label font (DejaVu Sans,
// render/font.hpp) and the per-finger colours of render/scene.hpp.
//
// Units: data in the caller's units (seconds, degrees, ...); sizes in pixels
// (SVG user units = pixels), origin top-left.
#pragma once

#include "render/image.hpp"
#include "render/scene.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rosemotion::report {

using render::Rgb;

/// One data series. Line: a polyline through the points in order (a NaN y
/// breaks it); Points: a small dot per point.
struct PlotSeries {
    enum class Style { Line, Points };
    std::string label;  ///< legend text; empty: not in the legend
    std::vector<double> x, y;
    Rgb color{0.12f, 0.47f, 0.71f};
    Style style = Style::Line;
    double width_px = 1.5;  ///< line width or dot diameter
    bool dashed = false;
};

/// A horizontal line across the plot (a bias or a limit of agreement) with
/// its label at the right end.
struct PlotRule {
    double y = 0;
    std::string label;
    Rgb color{0.13f, 0.14f, 0.16f};
    bool dashed = false;
};

/// A shaded band of x (a filled or estimated stretch of frames).
struct PlotBand {
    double x0 = 0, x1 = 0;
    Rgb color{0.85f, 0.85f, 0.85f};
};

struct Plot {
    std::string title;
    std::string x_label, y_label;  ///< with units, e.g. "time (s)", "angle (°)"
    std::vector<PlotSeries> series;
    std::vector<PlotRule> rules;
    std::vector<PlotBand> bands;
    std::optional<std::pair<double, double>> x_range, y_range;  ///< else from the data (and rules), padded
    bool legend = true;
};

/// The plot as a standalone SVG document (<svg> root with xmlns, width and
/// height in pixels; no external reference, fonts by family name). Long
/// series are thinned to at most ~4 points per pixel column (first, lowest,
/// highest, last), which draws the same picture.
std::string plot_svg(const Plot& plot, int width, int height);

/// The same plot drawn into an image of width x height pixels (anti-aliased
/// lines and dots, text from the embedded font), for PNG files.
render::Image plot_image(const Plot& plot, int width, int height);

/// "Nice" tick values (1, 2, 5 x 10^k steps) covering [lo, hi], about
/// `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target);

/// Colours of the report: the renderer's finger colours for fingers 0..4
/// (thumb .. pinky), then further distinct hues.
Rgb series_color(int index);

}  // namespace rosemotion::report
