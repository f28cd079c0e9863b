// Compare plots and output folder (docs/report.md 3.5).
#include "report/compare_plots.hpp"

#include "util/io_util.hpp"

#include <cstdio>
#include <filesystem>

namespace rosemotion::report {

Plot curves_plot(const CompareResult& r, const AngleSeries& ours, const AngleSeries& ref) {
    Plot p;
    char title[160];
    std::snprintf(title, sizeof title, "Ours and reference (offset %+.3f s, RMSE %.2f\xC2\xB0)", r.offset_s,
                  r.rmse_deg);
    p.title = title;
    p.x_label = "time (s)";
    p.y_label = "angle (\xC2\xB0)";
    PlotSeries a;
    a.label = "ours: " + ours.label;
    a.x = ours.t_s;
    a.y = ours.deg;
    a.color = series_color(3);  // the renderer's blue
    a.width_px = 1.8;
    PlotSeries b;
    b.label = ref.label.rfind("reference", 0) == 0 ? ref.label : "reference: " + ref.label;
    for (std::size_t i = 0; i < ref.t_s.size(); ++i) b.x.push_back(ref.t_s[i] + r.offset_s);
    b.y = ref.deg;
    b.color = series_color(0);  // red
    b.width_px = 1.5;
    b.dashed = true;
    p.series = {a, b};
    p.x_range = std::make_pair(std::min(a.x.front(), b.x.front()), std::max(a.x.back(), b.x.back()));
    return p;
}

Plot bland_altman_plot(const CompareResult& r) {
    Plot p;
    p.title = "Bland-Altman: difference against mean";
    p.x_label = "mean of ours and reference (\xC2\xB0)";
    p.y_label = "ours - reference (\xC2\xB0)";
    PlotSeries s;
    s.style = PlotSeries::Style::Points;
    s.width_px = 3;
    s.color = series_color(3);
    // At most ~4000 points: every k-th sample (the plot shows the spread).
    const std::size_t step = std::max<std::size_t>(1, r.t_s.size() / 4000);
    for (std::size_t i = 0; i < r.t_s.size(); i += step) {
        s.x.push_back((r.ours_deg[i] + r.ref_deg[i]) / 2);
        s.y.push_back(r.ours_deg[i] - r.ref_deg[i]);
    }
    p.series = {s};
    p.legend = false;
    char buf[64];
    std::snprintf(buf, sizeof buf, "bias %+.2f", r.bias_deg);
    p.rules.push_back({r.bias_deg, buf, {0.13f, 0.14f, 0.16f}, false});
    std::snprintf(buf, sizeof buf, "+1.96 sd %+.2f", r.loa_high_deg);
    p.rules.push_back({r.loa_high_deg, buf, series_color(0), true});
    std::snprintf(buf, sizeof buf, "-1.96 sd %+.2f", r.loa_low_deg);
    p.rules.push_back({r.loa_low_deg, buf, series_color(0), true});
    return p;
}

std::vector<std::string> write_compare_dir(const std::string& dir, const CompareResult& r, const AngleSeries& ours,
                                           const AngleSeries& ref) {
    namespace fs = std::filesystem;
    const Plot curves = curves_plot(r, ours, ref), ba = bland_altman_plot(r);
    std::string aligned = "t_s,ours_deg,ref_deg\n";
    char row[96];
    for (std::size_t i = 0; i < r.t_s.size(); ++i) {
        std::snprintf(row, sizeof row, "%.6f,%.6f,%.6f\n", r.t_s[i], r.ours_deg[i], r.ref_deg[i]);
        aligned += row;
    }
    const std::string names[] = {"compare.txt", "compare.json",     "aligned.csv",     "curves.svg",
                                 "curves.png",  "bland_altman.svg", "bland_altman.png"};
    const std::string data[] = {compare_text(r, ours, ref),
                                compare_json(r, ours, ref),
                                aligned,
                                plot_svg(curves, 960, 420),
                                render::encode_png(plot_image(curves, 960, 420), 6),
                                plot_svg(ba, 640, 480),
                                render::encode_png(plot_image(ba, 640, 480), 6)};
    CreatedDirectories made(dir);
    std::vector<FileContent> files;
    std::vector<std::string> paths;
    for (std::size_t i = 0; i < std::size(names); ++i) {
        paths.push_back((fs::path(dir) / names[i]).string());
        files.push_back({paths.back(), data[i]});
    }
    write_files_atomic(files);
    made.keep();
    return paths;
}

}  // namespace rosemotion::report
