// Scene building shared by the command line and the editor (scene_builder.hpp).
#include "render/scene_builder.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace rosemotion::render {

namespace {

bool same_name(const std::string& a, const std::string& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
           });
}

// The path of the options' trail joint over the window before `frame`,
// coloured and sized like the joint it traces.
std::optional<Trail> trail_of(const Animation& anim, const ViewOptions& o, int frame,
                              const std::vector<Figure>& figures) {
    double t = anim.time_s(frame);
    Trail tr;
    for (int f = std::max(o.trail_first_frame, anim.nearest_frame(t - o.trail_window_s)); f <= frame; ++f) {
        auto p = anim.joint_position(f, o.trail_joint);
        if (!p) continue;
        tr.points.push_back(*p);
        tr.ages.push_back(o.trail_window_s > 0 ? std::clamp((t - anim.time_s(f)) / o.trail_window_s, 0.0, 1.0) : 0.0);
    }
    for (const Figure& fig : figures)
        for (const FigureJoint& j : fig.joints)
            if (same_name(j.name, o.trail_joint)) {
                tr.part = j.part;
                tr.radius = 0.45 * j.radius;
            }
    if (tr.radius == 1 && !figures.empty() && !figures[0].joints.empty())
        tr.radius = 0.45 * figures[0].joints.back().radius;
    if (tr.points.size() < 2) return std::nullopt;
    return tr;
}

}  // namespace

Camera view_camera(const ViewOptions& o) {
    Camera c;
    apply_preset(c, o.view);
    if (o.orbit) {
        c.azimuth_deg = o.orbit->azimuth_deg;
        c.elevation_deg = o.orbit->elevation_deg;
    }
    if (o.distance) c.distance = *o.distance;
    c.orthographic = o.orthographic;
    return c;
}

Scene build_scene(const SceneInputs& in, const ViewOptions& o, int frame) {
    Scene s;
    s.figures = in.main.figures(frame);
    if (o.ghost == GhostSource::Reference) {
        s.ghosts = in.main.reference_figures(frame, o.reference);
    } else if (o.ghost == GhostSource::Animation && in.ghost) {
        int gf = in.ghost->nearest_frame(in.main.time_s(frame));
        if (in.ghost->frames() > 0) s.ghosts = in.ghost->figures(gf);
    }
    if (!o.trail_joint.empty())
        if (auto tr = trail_of(in.main, o, frame, s.figures)) s.trails.push_back(std::move(*tr));
    s.show_grid = o.grid;
    s.show_axes = o.axes;
    s.show_labels = o.labels;
    s.floor_y = in.main.floor_y();
    s.unit = in.main.unit();
    return s;
}

Scene build_scene_at(const SceneInputs& in, const ViewOptions& o, double t_s) {
    return build_scene(in, o, in.main.nearest_frame(t_s));
}

Framing frame_view(const SceneInputs& in, const ViewOptions& o, const Camera& camera, std::span<const int> frames,
                   double aspect) {
    Framing out{camera, 10};
    std::vector<Vec3> pts;
    int step = std::max<int>(1, static_cast<int>(frames.size() / 400));
    for (std::size_t i = 0; i < frames.size(); i += static_cast<std::size_t>(step)) {
        auto p = build_scene(in, o, frames[i]).framing_points();
        pts.insert(pts.end(), p.begin(), p.end());
    }
    Camera& c = out.camera;
    const double keep_distance = c.distance;
    const bool auto_distance = !o.distance;
    if (pts.empty()) {
        c.target = in.main.is_hand() ? Vec3{0, 200, 0} : Vec3{0, 0, 0};
        if (auto_distance) c.distance = in.main.is_hand() ? 600 : 500;
        out.grid_spacing = in.main.is_hand() ? 20 : 10;
        return out;
    }
    frame_points(c, pts, aspect);
    if (!auto_distance) c.distance = keep_distance;
    Vec3 lo = pts[0], hi = pts[0];
    for (Vec3 p : pts)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    out.grid_spacing = nice_grid_spacing(std::max({hi.x - lo.x, hi.z - lo.z, hi.y - lo.y}));
    return out;
}

std::string frame_caption(const Animation& anim, int frame) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "frame %d  \xC2\xB7  %.3f s", frame + 1, anim.time_s(frame));
    return buf;
}

std::vector<int> series_frames(int first, int last, int step) {
    std::vector<int> out;
    for (int f = first; f <= last; f += std::max(step, 1)) out.push_back(f);
    return out;
}

std::vector<int> evenly_spaced_frames(int first, int last, int count) {
    std::vector<int> out;
    const int cells = std::min(count, last - first + 1);
    for (int i = 0; i < cells; ++i)
        out.push_back(
            first +
            (cells == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(i) * (last - first) / (cells - 1)))));
    return out;
}

SheetLayout contact_sheet_layout(int cells, int columns, int cell_width, int cell_height) {
    SheetLayout l;
    l.cell_width = cell_width;
    l.cell_height = cell_height;
    l.columns = std::max(columns, 1);
    l.rows = (cells + l.columns - 1) / l.columns;
    l.gap = std::max(4, cell_width / 60);
    l.caption_px = std::clamp(cell_height / 14.0, 11.0, 24.0);
    l.caption_height = static_cast<int>(std::lround(l.caption_px * 1.7));
    l.header_px = std::clamp(l.caption_px * 1.15, 12.0, 28.0);
    l.header_height = static_cast<int>(std::lround(l.header_px * 2.0));
    l.width = l.columns * cell_width + (l.columns + 1) * l.gap;
    l.height = l.header_height + l.rows * (cell_height + l.caption_height) + l.rows * l.gap;
    return l;
}

int SheetLayout::cell_left(int i) const { return gap + (i % columns) * (cell_width + gap); }
int SheetLayout::cell_top(int i) const { return header_height + (i / columns) * (cell_height + caption_height + gap); }
Viewport SheetLayout::cell(int i) const {
    return {cell_left(i), height - cell_top(i) - cell_height, cell_width, cell_height};
}

void draw_view(Renderer& r, const SceneInputs& in, const ViewOptions& o, const Framing& framing, int frame,
               const Viewport& vp, bool show_scale) {
    Scene s = build_scene(in, o, frame);
    s.grid_spacing = framing.grid_spacing;
    s.show_scale = show_scale;
    r.draw(s, framing.camera, vp);
    if (o.caption) {
        const double px = std::clamp(vp.height / 40.0, 10.0, 22.0);
        r.draw_text(frame_caption(in.main, frame), 0.6 * px, 0.5 * px, px, RenderStyle{}.text, TextAlign::Left, vp,
                    true);
    }
}

void draw_contact_sheet(Renderer& r, const SceneInputs& in, const ViewOptions& o, const Framing& framing,
                        const SheetLayout& l, std::span<const int> frames, const std::string& header) {
    const Viewport all{0, 0, l.width, l.height};
    r.fill(all, Rgb{1, 1, 1});
    r.draw_text(header, l.gap, 0.5 * (l.header_height - l.header_px * 1.2), l.header_px, RenderStyle{}.text,
                TextAlign::Left, all);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const int k = static_cast<int>(i);
        draw_view(r, in, o, framing, frames[i], l.cell(k), false);  // the header says the scale once
        r.draw_text(frame_caption(in.main, frames[i]), l.cell_left(k) + 0.5 * l.cell_width,
                    l.cell_top(k) + l.cell_height + 0.5 * (l.caption_height - l.caption_px * 1.15), l.caption_px,
                    RenderStyle{}.text, TextAlign::Center, all);
    }
}

}  // namespace rosemotion::render
