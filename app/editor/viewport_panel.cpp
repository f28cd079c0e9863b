// The viewport's editor parts: the readout of the picked joint (name, its
// three angles in the current reference, position, tracking confidence)
// drawn over the viewport, and the VIEW section of the side panel (camera,
// grid, gizmo, labels, trail, ghost).
#include "editor/angle_model.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"
#include "editor/file_browser.hpp"
#include "editor/theme.hpp"

#include "model/hand_skeleton.hpp"
#include "render/scene_builder.hpp"
#include "util/error.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace rosemotion::editor {

namespace {

void tip(const char* text) {
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace

JointReadout EditorApp::joint_readout() const {
    JointReadout r;
    const PickedJoint& p = viewport_->picked();
    if (!p.valid()) return r;
    const int frame = transport_.frame();
    r.name = p.name;
    const render::Scene s = viewport_->scene_of(frame);
    for (const render::Figure& f : s.figures)
        for (const render::FigureJoint& j : f.joints)
            if (j.name == p.name) {
                r.present = true;
                r.position = j.position;
            }
    r.confidence = source_->hands_in_frame(frame) ? source_->confidence(frame) : 0.0;
    // Angles: the solved hand's node of that name at this frame, as the curves show them.
    if (angles_ && angles_->solved()) {
        int node = -1;
        for (int n = 0; n < kHandNodes; ++n)
            if (angles_->node_name(n) == p.name) node = n;
        const int f = node >= 0 ? angles_->frame_of_source(source_->source_frame(frame)) : -1;
        if (f >= 0 && !angles_->measured(f, {node, 0})) {
            r.why_no_angles = "not measured: no arm data in this frame (empty in the CSV export)";
        } else if (f >= 0) {
            r.has_angles = true;
            for (int a = 0; a < 3; ++a) r.angles_deg[static_cast<std::size_t>(a)] = angles_->value(f, {node, a});
        } else if (node < 0) {
            r.why_no_angles = "not a joint of the solved hand";
        } else {
            r.why_no_angles = "no angles here (outside in/out, or the hand is not tracked)";
        }
    } else {
        r.why_no_angles = "no joint angles for this file";
    }
    return r;
}

// A translucent box in the viewport's top-left corner, under the frame caption.
void EditorApp::draw_joint_readout(const LayoutRects::Rect& v) {
    const JointReadout r = joint_readout();
    if (r.name.empty()) return;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float font = ImGui::GetFontSize(), pad = 10, row = font + 4;
    char lines[4][160];
    std::snprintf(lines[0], sizeof lines[0], "%s", r.name.c_str());
    if (r.has_angles)
        std::snprintf(lines[1], sizeof lines[1], "X %7.2f\xC2\xB0   Y %7.2f\xC2\xB0   Z %7.2f\xC2\xB0   (%s%s)",
                      r.angles_deg[0], r.angles_deg[1], r.angles_deg[2], to_string(angles_->options().reference),
                      angles_->anybody_values() ? ", AnyBody values" : "");
    else
        std::snprintf(lines[1], sizeof lines[1], "%s", r.why_no_angles.c_str());
    if (r.present)
        std::snprintf(lines[2], sizeof lines[2], "at %.1f, %.1f, %.1f %s", r.position.x, r.position.y, r.position.z,
                      source_->unit().empty() ? "units" : source_->unit().c_str());
    else
        std::snprintf(lines[2], sizeof lines[2], "not in this frame");
    std::snprintf(lines[3], sizeof lines[3], "tracking confidence %.2f", r.confidence);
    const int n = source_->is_hand() ? 4 : 3;
    float w = 0;
    for (int i = 0; i < n; ++i) w = std::max(w, ImGui::CalcTextSize(lines[i]).x);
    // A ring around the joint in the view, the box under the frame caption (top left).
    float jx = 0, jy = 0;
    if (r.present && viewport_->to_window(r.position, viewport_->scene_of(transport_.frame()).radius(), jx, jy)) {
        dl->AddCircle(ImVec2(jx, jy), 11, palette::rgba(20, 21, 24, 200), 0, 4);
        dl->AddCircle(ImVec2(jx, jy), 11, palette::kAccent, 0, 2);
    }
    const float x = v.x + pad + 8, y = v.y + pad + font * 2.8f + 10;
    dl->AddRectFilled(ImVec2(x - 8, y - 6), ImVec2(x + w + 8, y + row * static_cast<float>(n) + 2),
                      palette::rgba(20, 21, 24, 215), 4);
    dl->AddRectFilled(ImVec2(x - 8, y - 6), ImVec2(x - 5, y + row * static_cast<float>(n) + 2), palette::kAccent, 2);
    for (int i = 0; i < n; ++i)
        dl->AddText(ImVec2(x, y + row * static_cast<float>(i)), i == 0 ? palette::kText : palette::kTextDim, lines[i]);
    readout_rect_ = {x - 8, y - 6, w + 16, row * static_cast<float>(n) + 8};
}

// Compact for 720p: the ghost, three toggles, and the camera under a
// collapsed header (the mouse and the view buttons are the usual way).
void EditorApp::draw_view_section() {
    Viewport3D& vp = *viewport_;
    ViewOptions& o = vp.options();
    const float font = ImGui::GetFontSize();
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("Ghost");
    ImGui::SameLine(font * 6.0f);
    ImGui::SetNextItemWidth(-1);
    int ghost = static_cast<int>(o.ghost);
    const char* ghosts[] = {"None", "Reference pose", "Another file\xE2\x80\xA6"};
    if (ImGui::Combo("##ghost", &ghost, ghosts, 3)) {
        if (ghost == 2 && vp.ghost_file().empty()) {
            browse_for_ghost_ = true;
            open_browser();
        } else {
            o.ghost = static_cast<GhostMode>(ghost);
        }
    }
    if (o.ghost == GhostMode::File)
        tip(("A translucent pose of " + vp.ghost_file() + " at the same time (choose again to change the file)")
                .c_str());
    else
        tip("A translucent second pose: the reference pose the angles are measured from, or another file at the same "
            "time");
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right) && o.ghost == GhostMode::File) {
        browse_for_ghost_ = true;
        open_browser();
    }
    ImGui::Checkbox("Labels", &o.labels);
    tip("Joint names in the view (a picked joint is always named)");
    ImGui::SameLine(0, 14);
    ImGui::Checkbox("Trail", &o.trail);
    tip("The path of the index fingertip (or the root of a body) over the last second");
    ImGui::SameLine(0, 14);
    ImGui::Checkbox("Grid", &o.grid);
    tip("The floor grid (G); the orientation gizmo is in the View menu");
    if (ImGui::CollapsingHeader("Camera")) {
        render::Camera& cam = vp.camera();
        float az = static_cast<float>(cam.azimuth_deg), el = static_cast<float>(cam.elevation_deg);
        float dist = static_cast<float>(cam.distance);
        ImGui::PushItemWidth(-font * 5.0f);
        if (ImGui::SliderFloat("Azimuth", &az, -180, 180, "%.0f\xC2\xB0")) cam.azimuth_deg = az;
        tip("Turn about the vertical axis (drag with the left button in the view)");
        if (ImGui::SliderFloat("Elevation", &el, -90, 90, "%.0f\xC2\xB0")) cam.elevation_deg = el;
        tip("Height of the eye above the floor plane");
        if (ImGui::DragFloat("Distance", &dist, std::max(1.0f, dist * 0.01f), 1.0f, 1e6f,
                             source_->unit().empty() ? "%.0f" : "%.0f mm"))
            cam.distance = std::max(1.0f, dist);
        tip("Eye to orbit centre (the mouse wheel in the view zooms)");
        ImGui::PopItemWidth();
    } else {
        tip("Azimuth, elevation and distance of the camera");
    }
    if (angles_) o.reference = angles_->options().reference;
}

// The browser chose a file for the ghost (not to open).
void EditorApp::set_ghost(const std::string& path) {
    try {
        viewport_->set_ghost_file(path);
    } catch (const std::exception& e) {
        error_ = dynamic_cast<const InputError*>(&e) ? e.what() : path + ": " + e.what();
    }
}

std::vector<int> EditorApp::range_positions() const {
    std::vector<int> p;
    const Clip& c = source_->clip();
    for (int i = c.in(); i <= c.out(); ++i) p.push_back(i);
    return p;
}

namespace {

// What the viewport shows, with its camera's view angles, for pictures that
// frame themselves over several frames (a series, a sheet).
render::ViewOptions printed_options(const Viewport3D& v) {
    render::ViewOptions o = v.scene_options();
    const render::Camera& cam = v.camera();
    o.orbit = render::ViewOptions::Orbit{cam.azimuth_deg, cam.elevation_deg};
    o.orthographic = cam.orthographic;
    return o;
}

// Draws into an offscreen target of w x h and reads it back, leaving the
// window's framebuffer bindings as they were.
template <class Draw>
render::Image draw_offscreen(const render::GlApi& gl, int w, int h, Draw&& draw) {
    GLint draw_fb = 0, read_fb = 0;
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fb);
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fb);
    render::Image img;
    {
        render::OffscreenTarget t(gl, w, h);
        t.bind();
        draw(t);
        t.read(img);
    }
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_fb));
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_fb));
    return img;
}

}  // namespace

// The series draws what the viewport shows (its camera, at the asked size);
// the sheet frames all its cells with the viewport's view angles, as
// `rosemotion render --sheet` does (render::frame_view, draw_contact_sheet).
PictureFns EditorApp::picture_fns() {
    PictureFns f;
    f.frame = [this](int position, int w, int h) { return viewport_->snapshot(position, w, h); };
    f.series = [this](const std::vector<int>& positions, int w, int h) -> std::function<render::Image(int)> {
        const render::SceneInputs in = viewport_->scene_inputs();
        const render::ViewOptions o = printed_options(*viewport_);
        std::vector<int> frames;
        for (int p : positions) frames.push_back(source_->animation_frame(p));
        const render::Framing framing =
            render::frame_view(in, o, render::view_camera(o), frames, static_cast<double>(w) / h);
        return [this, in, o, framing, w, h](int p) {
            render::ViewOptions op = o;
            op.trail_first_frame = source_->animation_frame(source_->run_start(p));  // not across a cut
            return draw_offscreen(renderer_->gl(), w, h, [&](render::OffscreenTarget& t) {
                render::draw_view(*renderer_, in, op, framing, source_->animation_frame(p), t.viewport());
            });
        };
    };
    f.sheet = [this](const std::vector<int>& positions, int columns, int cw, int ch) {
        const render::SceneInputs in = viewport_->scene_inputs();
        const render::ViewOptions o = printed_options(*viewport_);
        std::vector<int> frames;
        for (int p : positions) frames.push_back(source_->animation_frame(p));
        const render::SheetLayout layout =
            render::contact_sheet_layout(static_cast<int>(frames.size()), columns, cw, ch);
        if (layout.width > 16384 || layout.height > 16384)
            throw std::runtime_error("the contact sheet would be " + std::to_string(layout.width) + "x" +
                                     std::to_string(layout.height) + " pixels; use smaller cells or fewer of them");
        const render::Framing framing =
            render::frame_view(in, o, render::view_camera(o), frames, static_cast<double>(cw) / ch);
        const Clip& c = source_->clip();
        char head[512];
        std::snprintf(head, sizeof head,
                      "%s  \xC2\xB7  frames %d\xE2\x80\x93%d of the clip  \xC2\xB7  %zu cells  \xC2\xB7  grid %g%s%s",
                      std::filesystem::path(source_->path()).filename().string().c_str(), c.in() + 1, c.out() + 1,
                      frames.size(), framing.grid_spacing, source_->unit().empty() ? "" : " ", source_->unit().c_str());
        return draw_offscreen(renderer_->gl(), layout.width, layout.height, [&](render::OffscreenTarget&) {
            render::draw_contact_sheet(*renderer_, in, o, framing, layout, frames, head);
        });
    };
    return f;
}

}  // namespace rosemotion::editor
