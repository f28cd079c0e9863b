// Plot layout once, drawn through a small canvas interface by an SVG writer
// and by a software rasteriser (docs/report.md 2).
#include "report/plot.hpp"

#include "report/html.hpp"

#include "render/font.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

namespace rosemotion::report {

namespace {

constexpr Rgb kPaper{1.0f, 1.0f, 1.0f};
constexpr Rgb kPanel{0.965f, 0.969f, 0.976f};  // the renderer's background (RenderStyle)
constexpr Rgb kInk{0.13f, 0.14f, 0.16f};       // the renderer's text colour
constexpr Rgb kGrid{0.84f, 0.86f, 0.89f};
constexpr Rgb kAxis{0.42f, 0.45f, 0.50f};  // the renderer's grid line colour

enum class Align { Left, Center, Right };

// What a plot is drawn with; y grows downwards, pixels.
class Canvas {
public:
    virtual ~Canvas() = default;
    virtual void rect(double x, double y, double w, double h, Rgb fill) = 0;
    virtual void polyline(const std::vector<std::pair<double, double>>& pts, Rgb c, double width, bool dashed) = 0;
    virtual void dots(const std::vector<std::pair<double, double>>& pts, Rgb c, double diameter) = 0;
    /// Text whose top edge is at y.
    virtual void text(const std::string& s, double x, double y, double size, Rgb c, Align a) = 0;
    virtual double text_width(const std::string& s, double size) = 0;
};

// ---- the layout, shared by both canvases ------------------------------------------------

std::string tick_label(double v, double step) {
    char buf[32];
    const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), std::abs(v) < step * 1e-6 ? 0.0 : v);
    return buf;
}

std::pair<double, double> data_range(const Plot& p, bool x_axis) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const PlotSeries& s : p.series)
        for (double v : x_axis ? s.x : s.y)
            if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!x_axis)
        for (const PlotRule& r : p.rules) lo = std::min(lo, r.y), hi = std::max(hi, r.y);
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) lo -= 1, hi += 1;
    if (!x_axis) {
        const double pad = (hi - lo) * 0.05;
        lo -= pad, hi += pad;
    }
    return {lo, hi};
}

// Keeps at most first, lowest, highest and last point per pixel column of a
// polyline already in pixels (NaN breaks kept).
std::vector<std::vector<std::pair<double, double>>> thin_line(const std::vector<std::pair<double, double>>& pts) {
    std::vector<std::vector<std::pair<double, double>>> runs(1);
    auto flush_col = [&](std::vector<std::pair<double, double>>& col) {
        if (col.empty()) return;
        auto& run = runs.back();
        if (col.size() <= 4) {
            run.insert(run.end(), col.begin(), col.end());
        } else {
            auto lo = std::min_element(col.begin(), col.end(), [](auto& a, auto& b) { return a.second < b.second; });
            auto hi = std::max_element(col.begin(), col.end(), [](auto& a, auto& b) { return a.second < b.second; });
            run.push_back(col.front());
            if (lo < hi)
                run.push_back(*lo), run.push_back(*hi);
            else
                run.push_back(*hi), run.push_back(*lo);
            run.push_back(col.back());
        }
        col.clear();
    };
    std::vector<std::pair<double, double>> col;
    long col_x = std::numeric_limits<long>::min();
    for (const auto& p : pts) {
        if (!std::isfinite(p.second) || !std::isfinite(p.first)) {
            flush_col(col);
            if (!runs.back().empty()) runs.emplace_back();
            continue;
        }
        const long cx = std::lround(std::floor(p.first));
        if (cx != col_x) flush_col(col), col_x = cx;
        col.push_back(p);
    }
    flush_col(col);
    if (runs.back().empty()) runs.pop_back();
    return runs;
}

struct Frame {
    double left, top, right, bottom;  // the data area
    double x0, x1, y0, y1;            // data ranges
    double px(double x) const { return left + (x - x0) / (x1 - x0) * (right - left); }
    double py(double y) const { return bottom - (y - y0) / (y1 - y0) * (bottom - top); }
};

void draw_axes(Canvas& c, const Plot& p, const Frame& f, const std::vector<double>& xt, const std::vector<double>& yt,
               double fs) {
    c.rect(f.left, f.top, f.right - f.left, f.bottom - f.top, kPanel);
    for (const PlotBand& b : p.bands) {
        const double a = std::clamp(f.px(b.x0), f.left, f.right), z = std::clamp(f.px(b.x1), f.left, f.right);
        if (z > a) c.rect(a, f.top, std::max(z - a, 1.0), f.bottom - f.top, b.color);
    }
    const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
    for (double v : xt) {
        const double x = f.px(v);
        c.polyline({{x, f.top}, {x, f.bottom}}, kGrid, 1, false);
        c.text(tick_label(v, xstep), x, f.bottom + 4, fs, kInk, Align::Center);
    }
    for (double v : yt) {
        const double y = f.py(v);
        c.polyline({{f.left, y}, {f.right, y}}, kGrid, 1, false);
        c.text(tick_label(v, ystep), f.left - 5, y - fs * 0.6, fs, kInk, Align::Right);
    }
    c.polyline({{f.left, f.top}, {f.left, f.bottom}, {f.right, f.bottom}}, kAxis, 1, false);
    c.text(p.x_label, (f.left + f.right) / 2, f.bottom + fs + 9, fs, kInk, Align::Center);
    c.text(p.y_label, f.left - 5, f.top - fs - 6, fs, kInk, Align::Left);
}

void draw_data(Canvas& c, const Plot& p, const Frame& f) {
    for (const PlotSeries& s : p.series) {
        std::vector<std::pair<double, double>> pts;
        pts.reserve(s.x.size());
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            const bool in = s.y[i] >= f.y0 - (f.y1 - f.y0) && s.y[i] <= f.y1 + (f.y1 - f.y0);
            pts.emplace_back(f.px(s.x[i]), in ? f.py(s.y[i]) : std::numeric_limits<double>::quiet_NaN());
        }
        if (s.style == PlotSeries::Style::Points) {
            std::erase_if(pts, [](auto& q) { return !std::isfinite(q.second); });
            c.dots(pts, s.color, s.width_px);
        } else {
            for (const auto& run : thin_line(pts)) c.polyline(run, s.color, s.width_px, s.dashed);
        }
    }
    for (const PlotRule& r : p.rules) {
        const double y = f.py(r.y);
        c.polyline({{f.left, y}, {f.right, y}}, r.color, 1.3, r.dashed);
    }
}

// Rule labels at the right end of their lines, and the legend under the title.
void draw_labels(Canvas& c, const Plot& p, const Frame& f, double fs, double width) {
    std::vector<double> used;  // label tops so far: a label that would overlap one moves down
    for (const PlotRule& r : p.rules) {
        if (r.label.empty()) continue;
        double y = f.py(r.y) - fs * 0.6;
        for (bool moved = true; moved;) {
            moved = false;
            for (double u : used)
                if (std::abs(y - u) < fs + 2) y = u + fs + 2, moved = true;
        }
        used.push_back(y);
        c.text(r.label, f.right + 4, y, fs, r.color, Align::Left);
    }
    if (!p.legend) return;
    double x = f.left;
    double y = fs * 1.25 + 12;
    for (const PlotSeries& s : p.series) {
        if (s.label.empty()) continue;
        const double w = 22 + c.text_width(s.label, fs) + 14;
        if (x + w > width - 8 && x > f.left) x = f.left, y += fs + 5;
        if (s.style == PlotSeries::Style::Points)
            c.dots({{x + 9, y + fs * 0.55}}, s.color, std::max(5.0, s.width_px));
        else
            c.polyline({{x, y + fs * 0.55}, {x + 18, y + fs * 0.55}}, s.color, std::max(2.0, s.width_px), s.dashed);
        c.text(s.label, x + 22, y, fs, kInk, Align::Left);
        x += w;
    }
}

// Rows of the legend, to leave room above the data area.
int legend_rows(Canvas& c, const Plot& p, double fs, double left, double width) {
    if (!p.legend) return 0;
    int rows = 0;
    double x = left;
    for (const PlotSeries& s : p.series) {
        if (s.label.empty()) continue;
        const double w = 22 + c.text_width(s.label, fs) + 14;
        if (rows == 0) rows = 1;
        if (x + w > width - 8 && x > left) x = left, ++rows;
        x += w;
    }
    return rows;
}

void draw_plot(Canvas& c, const Plot& p, int width, int height) {
    const double fs = std::clamp(height / 25.0, 11.0, 15.0);
    c.rect(0, 0, width, height, kPaper);
    c.text(p.title, 10, 6, fs * 1.2, kInk, Align::Left);
    auto [x0, x1] = p.x_range ? *p.x_range : data_range(p, true);
    auto [y0, y1] = p.y_range ? *p.y_range : data_range(p, false);
    const std::vector<double> yt = nice_ticks(y0, y1, std::max(3, height / 60));
    double label_w = 0;
    for (double v : yt) label_w = std::max(label_w, c.text_width(tick_label(v, yt.size() > 1 ? yt[1] - yt[0] : 1), fs));
    double rule_w = 0;
    for (const PlotRule& r : p.rules) rule_w = std::max(rule_w, c.text_width(r.label, fs) + 8);
    Frame f{};
    f.left = std::max(44.0, label_w + 14);
    const int rows = legend_rows(c, p, fs, f.left, width);
    f.top = fs * 1.25 + 12 + rows * (fs + 5) + fs + 10;
    f.right = width - std::max(14.0, rule_w);
    f.bottom = height - (2 * fs + 18);
    if (f.right - f.left < 20 || f.bottom - f.top < 20) return;  // too small to draw a plot in
    f.x0 = x0, f.x1 = x1, f.y0 = y0, f.y1 = y1;
    const std::vector<double> xt = nice_ticks(x0, x1, std::max(3, width / 90));
    draw_axes(c, p, f, xt, yt, fs);
    draw_data(c, p, f);
    draw_labels(c, p, f, fs, width);
}

// ---- SVG ---------------------------------------------------------------------------------------

std::string hex(Rgb c) {
    char buf[8];
    auto b = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", b(c.r), b(c.g), b(c.b));
    return buf;
}

// SVG text: the page's escaping (&#39; is a character reference XML reads too).
std::string xml_escape(const std::string& s) { return html_escape(s); }

class SvgCanvas final : public Canvas {
public:
    std::string out;
    render::FontAtlas& metrics;
    explicit SvgCanvas(render::FontAtlas& m) : metrics(m) {}
    void rect(double x, double y, double w, double h, Rgb fill) override {
        char buf[160];
        std::snprintf(buf, sizeof buf, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"/>\n", x,
                      y, w, h, hex(fill).c_str());
        out += buf;
    }
    void polyline(const std::vector<std::pair<double, double>>& pts, Rgb c, double width, bool dashed) override {
        if (pts.size() < 2) return;
        out += "<polyline fill=\"none\" stroke=\"" + hex(c) + "\" stroke-width=\"" + num(width) +
               "\" stroke-linejoin=\"round\"" + (dashed ? " stroke-dasharray=\"6 4\"" : "") + " points=\"";
        for (const auto& p : pts) out += num(p.first) + "," + num(p.second) + " ";
        out += "\"/>\n";
    }
    void dots(const std::vector<std::pair<double, double>>& pts, Rgb c, double d) override {
        out += "<g fill=\"" + hex(c) + "\" fill-opacity=\"0.7\">";
        for (const auto& p : pts)
            out += "<circle cx=\"" + num(p.first) + "\" cy=\"" + num(p.second) + "\" r=\"" + num(d / 2) + "\"/>";
        out += "</g>\n";
    }
    void text(const std::string& s, double x, double y, double size, Rgb c, Align a) override {
        if (s.empty()) return;
        const char* anchor = a == Align::Left ? "start" : a == Align::Center ? "middle" : "end";
        // Sizes here are the font's pixel height (ascent - descent), as in
        // render/font.hpp; CSS font-size is the em, 1/1.164 of that for
        // DejaVu Sans (2048 units per em, ascent 1901, descent -483).
        const double ascent = metrics.ascent() * size / metrics.pixel_height();
        out += "<text x=\"" + num(x) + "\" y=\"" + num(y + ascent) + "\" font-size=\"" + num(size / 1.164) +
               "\" fill=\"" + hex(c) + "\" text-anchor=\"" + anchor + "\">" + xml_escape(s) + "</text>\n";
    }
    double text_width(const std::string& s, double size) override {
        return metrics.text_width(s) * size / metrics.pixel_height();
    }
    static std::string num(double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1f", v);
        return buf;
    }
};

render::FontAtlas& atlas(int px) {
    thread_local std::map<int, std::unique_ptr<render::FontAtlas>> cache;
    auto& a = cache[px];
    if (!a) a = std::make_unique<render::FontAtlas>(px);
    return *a;
}

// ---- raster ------------------------------------------------------------------------------------

class RasterCanvas final : public Canvas {
public:
    render::Image img;
    RasterCanvas(int w, int h) : img(w, h) {}

    void blend(int x, int y, Rgb c, double a) {
        if (x < 0 || y < 0 || x >= img.width || y >= img.height || a <= 0) return;
        a = std::min(a, 1.0);
        std::uint8_t* p = img.pixel(x, y);
        const float col[3] = {c.r, c.g, c.b};
        for (int k = 0; k < 3; ++k)
            p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1 - a) + std::clamp(col[k], 0.0f, 1.0f) * 255 * a));
        p[3] = 255;
    }
    void rect(double x, double y, double w, double h, Rgb fill) override {
        for (int yy = std::max(0, static_cast<int>(std::floor(y))); yy < std::min(img.height, int(std::ceil(y + h)));
             ++yy)
            for (int xx = std::max(0, static_cast<int>(std::floor(x))); xx < std::min(img.width, int(std::ceil(x + w)));
                 ++xx) {
                const double cov = (std::min(xx + 1.0, x + w) - std::max(double(xx), x)) *
                                   (std::min(yy + 1.0, y + h) - std::max(double(yy), y));
                blend(xx, yy, fill, cov);
            }
    }
    // A segment of the given width with round caps: coverage from the pixel
    // centre's distance to the segment. Per pixel the highest coverage of
    // the polyline's segments counts (no double blending at the joints).
    void polyline(const std::vector<std::pair<double, double>>& pts, Rgb c, double width, bool dashed) override {
        if (pts.size() < 2) return;
        const double hw = width / 2;
        std::map<std::pair<int, int>, double> cover;
        double run = 0;  // length along the line, for dashes
        for (std::size_t i = 1; i < pts.size(); ++i) {
            const auto [ax, ay] = pts[i - 1];
            const auto [bx, by] = pts[i];
            const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy, len = std::sqrt(len2);
            const int x0 = static_cast<int>(std::floor(std::min(ax, bx) - hw - 1)),
                      x1 = static_cast<int>(std::ceil(std::max(ax, bx) + hw + 1));
            const int y0 = static_cast<int>(std::floor(std::min(ay, by) - hw - 1)),
                      y1 = static_cast<int>(std::ceil(std::max(ay, by) + hw + 1));
            for (int y = std::max(0, y0); y <= std::min(img.height - 1, y1); ++y)
                for (int x = std::max(0, x0); x <= std::min(img.width - 1, x1); ++x) {
                    const double px = x + 0.5 - ax, py = y + 0.5 - ay;
                    const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0;
                    if (dashed && std::fmod(run + t * len, 10.0) >= 6.0) continue;
                    const double ex = px - t * dx, ey = py - t * dy;
                    const double cov = std::clamp(hw + 0.5 - std::sqrt(ex * ex + ey * ey), 0.0, 1.0);
                    if (cov > 0) {
                        double& v = cover[{x, y}];
                        v = std::max(v, cov);
                    }
                }
            run += len;
        }
        for (const auto& [xy, a] : cover) blend(xy.first, xy.second, c, a);
    }
    void dots(const std::vector<std::pair<double, double>>& pts, Rgb c, double d) override {
        const double r = d / 2;
        for (const auto& [cx, cy] : pts)
            for (int y = static_cast<int>(std::floor(cy - r - 1)); y <= static_cast<int>(std::ceil(cy + r + 1)); ++y)
                for (int x = static_cast<int>(std::floor(cx - r - 1)); x <= static_cast<int>(std::ceil(cx + r + 1));
                     ++x) {
                    const double dist = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
                    blend(x, y, c, 0.7 * std::clamp(r + 0.5 - dist, 0.0, 1.0));
                }
    }
    void text(const std::string& s, double x, double y, double size, Rgb c, Align a) override {
        if (s.empty()) return;
        const render::FontAtlas& f = atlas(static_cast<int>(std::lround(size)));
        const double w = f.text_width(s);
        const double left = a == Align::Left ? x : a == Align::Center ? x - w / 2 : x - w;
        for (const render::GlyphQuad& q :
             f.layout(s, static_cast<float>(std::round(left)), static_cast<float>(std::round(y)))) {
            for (int py = static_cast<int>(std::floor(q.y0)); py < static_cast<int>(std::ceil(q.y1)); ++py)
                for (int px = static_cast<int>(std::floor(q.x0)); px < static_cast<int>(std::ceil(q.x1)); ++px) {
                    const double u = q.u0 + (px + 0.5 - q.x0) / (q.x1 - q.x0) * (q.u1 - q.u0);
                    const double v = q.v0 + (py + 0.5 - q.y0) / (q.y1 - q.y0) * (q.v1 - q.v0);
                    blend(px, py, c, sample(f, u, v) / 255.0);
                }
        }
    }
    double text_width(const std::string& s, double size) override {
        return atlas(static_cast<int>(std::lround(size))).text_width(s);
    }
    // Bilinear sample of the atlas at texture coordinates (u, v).
    static double sample(const render::FontAtlas& f, double u, double v) {
        const double fx = u * f.width() - 0.5, fy = v * f.height() - 0.5;
        const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
        const double tx = fx - ix, ty = fy - iy;
        auto at = [&](int xx, int yy) -> double {
            if (xx < 0 || yy < 0 || xx >= f.width() || yy >= f.height()) return 0;
            return f.pixels()[static_cast<std::size_t>(yy) * f.width() + xx];
        };
        return (at(ix, iy) * (1 - tx) + at(ix + 1, iy) * tx) * (1 - ty) +
               (at(ix, iy + 1) * (1 - tx) + at(ix + 1, iy + 1) * tx) * ty;
    }
};

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
    std::vector<double> t;
    if (!(hi > lo) || target < 1) return t;
    const double raw = (hi - lo) / target;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) t.push_back(v);
    return t;
}

Rgb series_color(int index) {
    if (index >= 0 && index < 5) return render::part_color(static_cast<render::PartColor>(index));
    static const Rgb more[] = {{0.55f, 0.34f, 0.29f},
                               {0.89f, 0.47f, 0.76f},
                               {0.50f, 0.50f, 0.50f},
                               {0.74f, 0.74f, 0.13f},
                               {0.09f, 0.75f, 0.81f}};
    return more[static_cast<std::size_t>(std::max(0, index - 5)) % 5];
}

std::string plot_svg(const Plot& plot, int width, int height) {
    SvgCanvas c(atlas(32));
    char head[400];
    std::snprintf(head, sizeof head,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
                  "font-family=\"DejaVu Sans, Verdana, sans-serif\">\n",
                  width, height, width, height);
    c.out = head;
    draw_plot(c, plot, width, height);
    c.out += "</svg>\n";
    return std::move(c.out);
}

render::Image plot_image(const Plot& plot, int width, int height) {
    RasterCanvas c(width, height);
    draw_plot(c, plot, width, height);
    return std::move(c.img);
}

}  // namespace rosemotion::report
