#include "editor/viewport.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

namespace rosemotion::editor {

using namespace rosemotion::render;

// ---- TextureTarget ---------------------------------------------------------------------

TextureTarget::~TextureTarget() { release(); }

void TextureTarget::release() {
    if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
    if (color_) gl_.DeleteTextures(1, &color_);
    if (depth_) gl_.DeleteRenderbuffers(1, &depth_);
    fbo_ = color_ = depth_ = 0;
    width_ = height_ = 0;
}

void TextureTarget::show() {
    const ImVec2 pos = ImGui::GetCursorScreenPos();
    image_ = {&gl_, fbo_, reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(color_)),
              ImVec2(std::round(pos.x), std::round(pos.y)),
              ImVec2(static_cast<float>(width_), static_cast<float>(height_))};
    add_framebuffer_image(*ImGui::GetWindowDrawList(), image_);
    ImGui::Dummy(image_.size);
}

void TextureTarget::resize(int width, int height) {
    width = std::max(width, 1);
    height = std::max(height, 1);
    if (width == width_ && height == height_ && fbo_) return;
    release();
    GLint prev_fbo = 0, prev_tex = 0, prev_rb = 0;
    gl_.GetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
    gl_.GetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
    gl_.GetIntegerv(GL_RENDERBUFFER_BINDING, &prev_rb);
    gl_.GenTextures(1, &color_);
    gl_.BindTexture(GL_TEXTURE_2D, color_);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl_.GenRenderbuffers(1, &depth_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, depth_);
    gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_DEPTH_COMPONENT24, width, height);
    gl_.GenFramebuffers(1, &fbo_);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(prev_fbo));
    gl_.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(prev_tex));
    gl_.BindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(prev_rb));
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        release();
        throw std::runtime_error("the viewport framebuffer of " + std::to_string(width) + "x" + std::to_string(height) +
                                 " is incomplete (status " + std::to_string(status) + ")");
    }
    width_ = width;
    height_ = height;
}

// ---- Viewport3D ------------------------------------------------------------------------

namespace {

// Colours of the viewport on the editor's dark theme.
RenderStyle dark_style() {
    RenderStyle s;
    s.background = {0.115f, 0.122f, 0.137f};
    s.grid_line = {0.50f, 0.54f, 0.60f};
    s.ghost = {0.55f, 0.65f, 0.82f};
    s.text = {0.80f, 0.83f, 0.87f};
    return s;
}

}  // namespace

Viewport3D::Viewport3D(Renderer& renderer, const MotionSource& source)
    : renderer_(renderer), source_(source), target_(renderer.gl()) {
    render::apply_preset(camera_, ViewPreset::Front);
    frame_take();
}

render::SceneInputs Viewport3D::scene_inputs() const {
    render::SceneInputs in{source_.animation(), std::nullopt};
    if (ghost_source_) in.ghost = ghost_source_->animation();
    return in;
}

render::ViewOptions Viewport3D::scene_options() const {
    render::ViewOptions o;
    o.grid = options_.grid;
    o.axes = options_.axes;
    o.labels = options_.labels;
    if (options_.ghost == GhostMode::Reference) {
        o.ghost = GhostSource::Reference;
        o.reference = options_.reference;
    } else if (options_.ghost == GhostMode::File && ghost_source_) {
        o.ghost = GhostSource::Animation;
    }
    if (options_.trail) {
        const Animation& a = source_.animation();
        std::string j = options_.trail_joint;
        if (j.empty() || !a.has_joint(j)) {
            j.clear();
            for (const char* c : {"RightHandIndex4_Nub", "LeftHandIndex4_Nub"})
                if (a.has_joint(c)) {
                    j = c;
                    break;
                }
            if (j.empty() && !a.joint_names().empty()) j = a.joint_names().front();
        }
        o.trail_joint = j;
        o.trail_window_s = options_.trail_window_s;
    }
    return o;
}

// The scene builder's scene of the source frame behind the position, the
// picked joint drawn as a label even with labels off.
Scene Viewport3D::scene_of(int frame) const {
    render::ViewOptions o = scene_options();
    o.trail_first_frame = source_.animation_frame(source_.run_start(frame));  // not across a cut
    Scene s = build_scene(scene_inputs(), o, source_.animation_frame(frame));
    s.grid_spacing = grid_spacing_;
    if (picked_.valid() && !options_.labels)
        for (Figure& f : s.figures)
            for (FigureJoint& j : f.joints)
                if (j.name != picked_.name) j.label.clear();
    if (picked_.valid() && !options_.labels) s.show_labels = true;
    return s;
}

void Viewport3D::set_ghost_file(const std::string& path) {
    std::unique_ptr<MotionSource> g = open_motion_source(path);
    ghost_source_ = std::move(g);
    ghost_path_ = path;
    options_.ghost = GhostMode::File;
    invalidate();
}

bool Viewport3D::to_window(Vec3 p, double scene_radius, float& x, float& y) const {
    const Viewport vp{0, 0, std::max(1, static_cast<int>(w_)), std::max(1, static_cast<int>(h_))};
    const auto q = project(camera_, vp, scene_radius, p);
    if (!q) return false;
    x = x_ + static_cast<float>(q->px);
    y = y_ + static_cast<float>(q->py);
    return true;
}

PickedJoint Viewport3D::pick(int frame, float x, float y, float max_px) const {
    PickedJoint best;
    const Scene s = scene_of(frame);
    const double radius = s.radius();
    float best_d2 = max_px * max_px;
    for (int fi = 0; fi < static_cast<int>(s.figures.size()); ++fi) {
        const Figure& f = s.figures[static_cast<std::size_t>(fi)];
        for (int ji = 0; ji < static_cast<int>(f.joints.size()); ++ji) {
            const FigureJoint& j = f.joints[static_cast<std::size_t>(ji)];
            if (!j.visible) continue;
            float px = 0, py = 0;
            if (!to_window(j.position, radius, px, py)) continue;
            const float d2 = (px - x) * (px - x) + (py - y) * (py - y);
            if (d2 < best_d2) {
                best_d2 = d2;
                best = {fi, ji, j.name, j.position};
            }
        }
    }
    return best;
}

void Viewport3D::frame_take() {
    std::vector<Vec3> pts;
    const int n = source_.frames();
    const int step = std::max(1, n / 300);
    for (int f = 0; f < n; f += step) {
        auto p = scene_of(f).framing_points();
        pts.insert(pts.end(), p.begin(), p.end());
    }
    frame_on(pts);
}

void Viewport3D::frame_figures(int frame) {
    auto pts = scene_of(frame).framing_points();
    if (pts.empty())
        frame_take();  // nothing tracked in this frame
    else
        frame_on(pts);
}

void Viewport3D::frame_on(const std::vector<Vec3>& pts) {
    if (pts.empty()) {
        camera_.target = source_.is_hand() ? Vec3{0, 200, 0} : Vec3{0, 0, 0};
        camera_.distance = source_.is_hand() ? 600 : 500;
        return;
    }
    const double aspect = w_ > 1 && h_ > 1 ? static_cast<double>(w_) / h_ : 16.0 / 9;
    frame_points(camera_, pts, aspect, 0.15);
    Vec3 lo = pts[0], hi = pts[0];
    for (Vec3 p : pts)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    grid_spacing_ = nice_grid_spacing(std::max({hi.x - lo.x, hi.z - lo.z, hi.y - lo.y}));
}

void Viewport3D::apply_preset(ViewPreset preset) {
    render::apply_preset(camera_, preset);
    frame_take();
}

void Viewport3D::handle_mouse(int frame) {
    ImGuiIO& io = ImGui::GetIO();
    // A click without a drag picks the joint under the mouse (or clears the pick).
    if (ImGui::IsItemDeactivated() && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
        io.MouseDragMaxDistanceSqr[0] < 9 && !io.KeyShift)
        picked_ = pick(frame, io.MousePos.x, io.MousePos.y);
    const Viewport vp{0, 0, std::max(1, static_cast<int>(w_)), std::max(1, static_cast<int>(h_))};
    // Drags that started on the image keep going when the mouse leaves it;
    // the press frame itself does not move (the mouse may have jumped there).
    if (ImGui::IsItemActive() && !ImGui::IsItemActivated()) {
        const ImVec2 d = io.MouseDelta;
        const bool middle = ImGui::IsMouseDown(ImGuiMouseButton_Middle);
        const bool left = ImGui::IsMouseDown(ImGuiMouseButton_Left);
        if (middle || (left && io.KeyShift))
            camera_.pan(d.x, d.y, vp);
        else if (left)
            camera_.orbit(-0.4 * d.x, 0.4 * d.y);
    }
    if (ImGui::IsItemHovered() && io.MouseWheel != 0) camera_.zoom(std::pow(0.88, static_cast<double>(io.MouseWheel)));
}

void Viewport3D::draw(int frame, float width, float height) {
    ImVec2 pos = ImGui::GetCursorScreenPos();
    x_ = pos.x;
    y_ = pos.y;
    w_ = std::max(1.0f, std::floor(width));
    h_ = std::max(1.0f, std::floor(height));
    target_.resize(static_cast<int>(w_), static_cast<int>(h_));

    const Camera& c = camera_;
    const Camera& d = drawn_.camera;
    const int shown = source_.animation_frame(frame);
    const int trail_first = options_.trail ? source_.animation_frame(source_.run_start(frame)) : -1;
    const bool same = drawn_.frame >= 0 && drawn_.shown == shown && drawn_.trail_first == trail_first &&
                      drawn_.width == target_.width() && drawn_.height == target_.height() &&
                      drawn_.grid_spacing == grid_spacing_ && drawn_.options == options_ &&
                      drawn_.ghost_path == ghost_path_ && drawn_.picked == picked_.name && c.target.x == d.target.x &&
                      c.target.y == d.target.y && c.target.z == d.target.z && c.azimuth_deg == d.azimuth_deg &&
                      c.elevation_deg == d.elevation_deg && c.distance == d.distance && c.fov_y_deg == d.fov_y_deg &&
                      c.orthographic == d.orthographic;
    if (!same) {
        const GlApi& gl = renderer_.gl();
        GLint prev_fbo = 0;
        gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev_fbo);
        gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, target_.framebuffer());
        renderer_.draw(scene_of(frame), camera_, Viewport{0, 0, target_.width(), target_.height()}, dark_style());
        gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(prev_fbo));
        drawn_ = {frame,   shown,    trail_first,   target_.width(), target_.height(),
                  camera_, options_, grid_spacing_, ghost_path_,     picked_.name};
        ++draws_;
    }

    target_.show();
    // Make the image an active item for drags (ImGui::Image is not interactive).
    ImGui::SetCursorScreenPos(pos);
    ImGui::InvisibleButton("##viewport", ImVec2(w_, h_),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle);
    handle_mouse(frame);
}

render::Image Viewport3D::snapshot(int frame, int width, int height) {
    const GlApi& gl = renderer_.gl();
    GLint draw_fb = 0, read_fb = 0;
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fb);
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fb);
    render::Image img;
    {
        render::OffscreenTarget t(gl, std::max(1, width), std::max(1, height));
        t.bind();
        renderer_.draw(scene_of(frame), camera_, t.viewport(), dark_style());
        t.read(img);
    }
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_fb));
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_fb));
    return img;
}

}  // namespace rosemotion::editor
