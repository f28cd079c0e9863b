// The renderer. Sections: set-up, offscreen target, impostors, draw
// (figures and trails, grid, ghosts, gizmo, overlays), text.
#include "render/renderer.hpp"

#include "render/font.hpp"
#include "render/gl_state.hpp"
#include "render/image.hpp"
#include "render/shader.hpp"

#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

namespace rosemotion::render {

namespace {

struct Instance {
    float a[4];
    float b[4];
    float color[4];
};

Instance make_instance(Vec3 a, double ra, Vec3 b, double rb, Rgb c) {
    return {{static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(a.z), static_cast<float>(ra)},
            {static_cast<float>(b.x), static_cast<float>(b.y), static_cast<float>(b.z), static_cast<float>(rb)},
            {c.r, c.g, c.b, 1.0f}};
}

Rgb mix(Rgb a, Rgb b, float t) { return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t}; }

void append_figure(std::vector<Instance>& out, const Figure& f) {
    for (const FigureBone& b : f.bones) {
        const FigureJoint& ja = f.joints[static_cast<std::size_t>(b.a)];
        const FigureJoint& jb = f.joints[static_cast<std::size_t>(b.b)];
        if (!ja.visible || !jb.visible) continue;
        out.push_back(make_instance(ja.position, b.radius_a, jb.position, b.radius_b, part_color(b.part)));
    }
    for (const FigureJoint& j : f.joints)
        if (j.visible) out.push_back(make_instance(j.position, j.radius, j.position, j.radius, joint_color(j.part)));
}

}  // namespace

struct Renderer::Impl {
    GlApi gl;
    RendererOptions options;
    std::unique_ptr<ShaderProgram> impostor, grid, text;
    GLuint vao = 0, empty_vao = 0, instance_vbo = 0, text_vao = 0, text_vbo = 0;
    struct Atlas {
        std::unique_ptr<FontAtlas> font;
        GLuint texture = 0;
    };
    std::map<int, Atlas> atlases;

    // One impostor draw; pass 0 interior, 1 rim, 2 hard edges.
    void draw_impostors(const std::vector<Instance>& inst, const Camera& cam, const Viewport& vp, double radius,
                        const float* ghost_rgb, float alpha, int pass);
    // Solid impostors, anti-aliased (interior, then rims) or hard-edged.
    void draw_solid(const std::vector<Instance>& inst, const Camera& cam, const Viewport& vp, double radius);
    // The passes of draw(), in order: figures and trails, the floor grid,
    // the ghosts, the gizmo's arrows (its letters are overlays).
    void draw_figures_and_trails(const Scene& scene, const Camera& cam, const Viewport& vp, double radius,
                                 const RenderStyle& style);
    void draw_grid(const Scene& scene, const Camera& cam, const Viewport& vp, double radius, const RenderStyle& style);
    void draw_ghosts(const Scene& scene, const Camera& cam, const Viewport& vp, double radius,
                     const RenderStyle& style);
    void draw_gizmo(const Camera& gizmo_cam, const Viewport& gizmo_vp, const Viewport& target);
    Atlas& atlas(int px);
};

// ---- set-up ---------------------------------------------------------------------------

Renderer::Renderer(GlProcLoader loader, const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.options = options;
    m.gl.load(loader);
    GlApi& gl = m.gl;
    GLint major = 0, minor = 0;
    gl.GetIntegerv(GL_MAJOR_VERSION, &major);
    gl.GetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < 33)
        throw std::runtime_error("the GL context is OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
                                 "; the renderer needs 3.3 core or newer");
    bool chk = options.check_interface;
    m.impostor =
        std::make_unique<ShaderProgram>(gl, embedded_shader("impostor.vert"), embedded_shader("impostor.frag"), chk);
    m.grid = std::make_unique<ShaderProgram>(gl, embedded_shader("grid.vert"), embedded_shader("grid.frag"), chk);
    m.text = std::make_unique<ShaderProgram>(gl, embedded_shader("text.vert"), embedded_shader("text.frag"), chk);

    GlStateGuard guard(gl);
    gl.GenVertexArrays(1, &m.vao);
    gl.GenBuffers(1, &m.instance_vbo);
    gl.BindVertexArray(m.vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, m.instance_vbo);
    for (GLuint i = 0; i < 3; ++i) {
        gl.EnableVertexAttribArray(i);
        gl.VertexAttribPointer(i, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                               reinterpret_cast<const void*>(static_cast<std::uintptr_t>(i * 16)));
        gl.VertexAttribDivisor(i, 1);
    }
    gl.GenVertexArrays(1, &m.empty_vao);
    gl.GenVertexArrays(1, &m.text_vao);
    gl.GenBuffers(1, &m.text_vbo);
    gl.BindVertexArray(m.text_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, m.text_vbo);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 16, nullptr);
}

Renderer::~Renderer() {
    Impl& m = *impl_;
    GlApi& gl = m.gl;
    for (auto& [px, a] : m.atlases) gl.DeleteTextures(1, &a.texture);
    gl.DeleteBuffers(1, &m.instance_vbo);
    gl.DeleteBuffers(1, &m.text_vbo);
    gl.DeleteVertexArrays(1, &m.vao);
    gl.DeleteVertexArrays(1, &m.text_vao);
    gl.DeleteVertexArrays(1, &m.empty_vao);
}

const GlApi& Renderer::gl() const { return impl_->gl; }

std::string Renderer::gl_description() const {
    auto s = [&](GLenum e) {
        const GLubyte* p = impl_->gl.GetString(e);
        return p ? std::string(reinterpret_cast<const char*>(p)) : std::string("?");
    };
    return "OpenGL " + s(GL_VERSION) + ", " + s(GL_RENDERER);
}

std::vector<std::string> Renderer::interface_problems() const {
    std::vector<std::string> out;
    for (auto* p : {impl_->impostor.get(), impl_->grid.get(), impl_->text.get()})
        out.insert(out.end(), p->problems().begin(), p->problems().end());
    return out;
}

// ---- offscreen target ---------------------------------------------------------------------

OffscreenTarget::OffscreenTarget(const GlApi& gl, int w, int h) : gl_(gl), width_(w), height_(h) {
    GLint rb = 0, dfb = 0, rfb = 0;
    gl.GetIntegerv(GL_RENDERBUFFER_BINDING, &rb);
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &dfb);
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &rfb);
    gl.GenFramebuffers(1, &fbo_);
    gl.GenRenderbuffers(1, &color_);
    gl.GenRenderbuffers(1, &depth_);
    gl.BindRenderbuffer(GL_RENDERBUFFER, color_);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, w, h);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth_);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_DEPTH_COMPONENT24, w, h);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl.BindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(rb));
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(dfb));
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(rfb));
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "the %dx%d offscreen framebuffer is incomplete (status 0x%04X)", w, h, status);
        throw std::runtime_error(buf);
    }
}

OffscreenTarget::~OffscreenTarget() {
    gl_.DeleteFramebuffers(1, &fbo_);
    gl_.DeleteRenderbuffers(1, &color_);
    gl_.DeleteRenderbuffers(1, &depth_);
}

void OffscreenTarget::bind() const { gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_); }

void OffscreenTarget::read(Image& out) const {
    if (out.width != width_ || out.height != height_) out = Image(width_, height_);
    GLint rfb = 0, pack = 4;
    gl_.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &rfb);
    gl_.GetIntegerv(GL_PACK_ALIGNMENT, &pack);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
    gl_.PixelStorei(GL_PACK_ALIGNMENT, pack);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(rfb));
    // GL rows run bottom-up; PNG and Image want the top row first.
    const std::size_t row = static_cast<std::size_t>(width_) * 4;
    std::vector<std::uint8_t> tmp(row);
    for (int y = 0; y < height_ / 2; ++y) {
        std::uint8_t* a = out.rgba.data() + static_cast<std::size_t>(y) * row;
        std::uint8_t* b = out.rgba.data() + static_cast<std::size_t>(height_ - 1 - y) * row;
        std::memcpy(tmp.data(), a, row);
        std::memcpy(a, b, row);
        std::memcpy(b, tmp.data(), row);
    }
}

// ---- impostors -------------------------------------------------------------------------------

void Renderer::Impl::draw_impostors(const std::vector<Instance>& inst, const Camera& cam, const Viewport& vp,
                                    double radius, const float* ghost_rgb, float alpha, int pass) {
    if (inst.empty()) return;
    // u_inv_proj inverts the float matrix the shader has (in double), so that
    // depths reconstructed from it agree with u_proj to float precision.
    const Mat4 view(cam.view()), proj(cam.projection(vp.aspect(), radius));
    const Mat4 inv(glm::inverse(DMat4(proj)));
    // Key light from the upper left, in front (view space).
    Vec3 light = normalized(Vec3{-0.45, 0.65, 0.62});
    impostor->use();
    impostor->set_matrix("u_view", glm::value_ptr(view));
    impostor->set_matrix("u_proj", glm::value_ptr(proj));
    impostor->set_matrix("u_inv_proj", glm::value_ptr(inv));
    impostor->set("u_viewport_size", static_cast<float>(vp.width), static_cast<float>(vp.height));
    impostor->set("u_viewport", static_cast<float>(vp.x), static_cast<float>(vp.y), static_cast<float>(vp.width),
                  static_cast<float>(vp.height));
    impostor->set("u_light_dir", static_cast<float>(light.x), static_cast<float>(light.y), static_cast<float>(light.z));
    if (ghost_rgb)
        impostor->set("u_ghost", ghost_rgb[0], ghost_rgb[1], ghost_rgb[2], 1.0f);
    else
        impostor->set("u_ghost", 0.0f, 0.0f, 0.0f, 0.0f);
    impostor->set("u_pass", pass);
    impostor->set("u_alpha", alpha);
    impostor->check_ready();
    gl.BindVertexArray(vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(inst.size() * sizeof(Instance)), inst.data(),
                  GL_STREAM_DRAW);
    gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(inst.size()));
}

void Renderer::Impl::draw_solid(const std::vector<Instance>& inst, const Camera& cam, const Viewport& vp,
                                double radius) {
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.DepthMask(GL_TRUE);
    gl.Disable(GL_BLEND);
    if (!options.antialias) {
        draw_impostors(inst, cam, vp, radius, nullptr, 1.0f, 2);
        return;
    }
    draw_impostors(inst, cam, vp, radius, nullptr, 1.0f, 0);
    gl.Enable(GL_BLEND);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
    gl.DepthMask(GL_FALSE);
    gl.DepthFunc(GL_LEQUAL);
    draw_impostors(inst, cam, vp, radius, nullptr, 1.0f, 1);
    gl.DepthMask(GL_TRUE);
    gl.Disable(GL_BLEND);
    gl.DepthFunc(GL_LESS);
}

// ---- the passes of draw() ---------------------------------------------------------------------------

void Renderer::Impl::draw_figures_and_trails(const Scene& scene, const Camera& cam, const Viewport& vp, double radius,
                                             const RenderStyle& style) {
    std::vector<Instance> inst;
    for (const Figure& f : scene.figures) append_figure(inst, f);
    for (const Trail& t : scene.trails)
        for (std::size_t i = 0; i + 1 < t.points.size(); ++i) {
            float age = static_cast<float>(0.5 * (t.ages[i] + t.ages[i + 1]));
            Rgb c = mix(part_color(t.part), style.background, 0.75f * age);
            double ra = t.radius * (1.0 - 0.5 * t.ages[i]), rb = t.radius * (1.0 - 0.5 * t.ages[i + 1]);
            inst.push_back(make_instance(t.points[i], ra, t.points[i + 1], rb, c));
        }
    draw_solid(inst, cam, vp, radius);
}

// Floor grid (depth-tested, not written, blended).
void Renderer::Impl::draw_grid(const Scene& scene, const Camera& cam, const Viewport& vp, double radius,
                               const RenderStyle& style) {
    gl.Enable(GL_BLEND);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
    gl.DepthMask(GL_FALSE);
    gl.DepthFunc(GL_LEQUAL);
    const Mat4 vpm(cam.view_projection(vp.aspect(), radius));
    double extent =
        std::max(scene.grid_spacing * 5 * std::ceil(radius * 3.0 / (scene.grid_spacing * 5)), scene.grid_spacing * 10);
    double sx = scene.grid_spacing * 5;
    Vec3 centre{std::round(cam.target.x / sx) * sx, scene.floor_y, std::round(cam.target.z / sx) * sx};
    grid->use();
    grid->set_matrix("u_view_proj", glm::value_ptr(vpm));
    grid->set("u_center", static_cast<float>(centre.x), static_cast<float>(centre.y), static_cast<float>(centre.z));
    grid->set("u_extent", static_cast<float>(extent));
    grid->set("u_spacing", static_cast<float>(scene.grid_spacing));
    grid->set("u_line_color", style.grid_line.r, style.grid_line.g, style.grid_line.b);
    grid->check_ready();
    gl.BindVertexArray(empty_vao);
    gl.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl.DepthMask(GL_TRUE);
    gl.Disable(GL_BLEND);
}

// Ghosts: depth of the front-most ghost surface first, then its colour
// blended once per pixel (no darker overlaps), then its rims.
void Renderer::Impl::draw_ghosts(const Scene& scene, const Camera& cam, const Viewport& vp, double radius,
                                 const RenderStyle& style) {
    std::vector<Instance> g;
    for (const Figure& f : scene.ghosts) append_figure(g, f);
    const float ghost[3] = {style.ghost.r, style.ghost.g, style.ghost.b};
    gl.DepthFunc(GL_LESS);
    gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    draw_impostors(g, cam, vp, radius, ghost, 1.0f, options.antialias ? 0 : 2);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl.DepthMask(GL_FALSE);
    gl.DepthFunc(GL_LEQUAL);
    gl.Enable(GL_BLEND);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
    draw_impostors(g, cam, vp, radius, ghost, style.ghost_alpha, options.antialias ? 0 : 2);
    if (options.antialias) draw_impostors(g, cam, vp, radius, ghost, style.ghost_alpha, 1);
    gl.Disable(GL_BLEND);
    gl.DepthMask(GL_TRUE);
}

// The gizmo's arrows in its own corner viewport (depth cleared there); the
// target's viewport and scissor are restored after.
void Renderer::Impl::draw_gizmo(const Camera& gcam, const Viewport& gvp, const Viewport& target) {
    gl.Scissor(gvp.x, gvp.y, gvp.width, gvp.height);
    gl.Viewport(gvp.x, gvp.y, gvp.width, gvp.height);
    gl.Clear(GL_DEPTH_BUFFER_BIT);
    std::vector<Instance> gi;
    const Rgb axis_colors[3] = {{0.85f, 0.26f, 0.26f}, {0.30f, 0.66f, 0.30f}, {0.26f, 0.42f, 0.86f}};
    for (int k = 0; k < 3; ++k) {
        Vec3 d;
        d[k] = 1;
        gi.push_back(make_instance({0, 0, 0}, 0.06, d * 0.70, 0.06, axis_colors[k]));
        gi.push_back(make_instance(d * 0.64, 0.15, d * 1.0, 0.02, axis_colors[k]));
    }
    gi.push_back(make_instance({0, 0, 0}, 0.12, {0, 0, 0}, 0.12, {0.55f, 0.55f, 0.58f}));
    draw_solid(gi, gcam, gvp, 1.2);
    gl.Viewport(target.x, target.y, target.width, target.height);
    gl.Scissor(target.x, target.y, target.width, target.height);
}

// ---- draw ------------------------------------------------------------------------------------------

void Renderer::draw(const Scene& scene, const Camera& cam, const Viewport& target, const RenderStyle& style) {
    Impl& m = *impl_;
    GlApi& gl = m.gl;
    GlStateGuard guard(gl);
    const int w = target.width, h = target.height;
    const Viewport& vp = target;
    const double radius = scene.radius();

    gl.Viewport(target.x, target.y, w, h);
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(target.x, target.y, w, h);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_STENCIL_TEST);
    gl.Disable(GL_PRIMITIVE_RESTART);
    gl.Disable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    gl.PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl.DepthMask(GL_TRUE);
    gl.ClearDepth(1.0);
    gl.ClearColor(style.background.r, style.background.g, style.background.b, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    m.draw_figures_and_trails(scene, cam, vp, radius, style);
    if (scene.show_grid && cam.elevation_deg > -89.0) m.draw_grid(scene, cam, vp, radius, style);
    if (!scene.ghosts.empty()) m.draw_ghosts(scene, cam, vp, radius, style);

    // Orientation gizmo in the lower-left corner: the world axes as arrows,
    // seen with the camera's rotation.
    const int gsize = std::max(36, static_cast<int>(std::min(w, h) * 0.16));
    const bool gizmo = scene.show_axes && w > 2 * gsize && h > 2 * gsize;
    Camera gcam;
    const Viewport gvp{target.x, target.y, gsize, gsize};
    if (gizmo) {
        gcam.azimuth_deg = cam.azimuth_deg;
        gcam.elevation_deg = cam.elevation_deg;
        gcam.orthographic = true;
        gcam.target = {0, 0, 0};
        gcam.distance = 1.45 / std::tan(0.5 * gcam.fov_y_deg * kDegToRad);
        m.draw_gizmo(gcam, gvp, target);
    }

    // Overlays.
    gl.Disable(GL_DEPTH_TEST);
    const double text_px = std::clamp(h / 40.0, 10.0, 22.0);
    if (scene.show_labels) {
        Vec3 r, u, b;
        cam.axes(r, u, b);
        for (const Figure& f : scene.figures)
            for (const FigureJoint& j : f.joints) {
                if (!j.visible || j.label.empty()) continue;
                auto p = project(cam, vp, radius, j.position);
                auto q = project(cam, vp, radius, j.position + r * j.radius);
                if (!p) continue;
                double rpx = q ? std::fabs(q->px - p->px) : 4;
                draw_text(j.label, p->px + rpx + 2, p->py - 0.5 * text_px, 0.8 * text_px, style.text, TextAlign::Left,
                          target, true);
            }
    }
    if (gizmo) {
        const char* names[3] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k) {
            Vec3 d;
            d[k] = 1.25;
            auto p = project(gcam, gvp, 1.2, d);
            if (!p) continue;
            double fy = h - gsize + p->py;  // the gizmo sits at the bottom of the target
            draw_text(names[k], p->px, fy - 0.5 * text_px, 0.85 * text_px, style.text, TextAlign::Center, target, true);
        }
    }
    if (scene.show_scale && scene.show_grid) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "grid %g%s%s", scene.grid_spacing, scene.unit.empty() ? "" : " ",
                      scene.unit.c_str());
        draw_text(buf, w - 0.6 * text_px, h - 1.5 * text_px, 0.85 * text_px, style.text, TextAlign::Right, target,
                  true);
    }
}

void Renderer::fill(const Viewport& r, Rgb c) {
    GlApi& gl = impl_->gl;
    GlStateGuard guard(gl);
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(r.x, r.y, r.width, r.height);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl.ClearColor(c.r, c.g, c.b, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
}

// ---- text -------------------------------------------------------------------------------------------

Renderer::Impl::Atlas& Renderer::Impl::atlas(int px) {
    auto it = atlases.find(px);
    if (it != atlases.end()) return it->second;
    Atlas a;
    a.font = std::make_unique<FontAtlas>(px);
    gl.GenTextures(1, &a.texture);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, a.texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, a.font->width(), a.font->height(), 0, GL_RED, GL_UNSIGNED_BYTE,
                  a.font->pixels().data());
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return atlases.emplace(px, std::move(a)).first->second;
}

double Renderer::text_width(const std::string& text, double size_px) {
    GlStateGuard guard(impl_->gl);
    return impl_->atlas(std::max(6, static_cast<int>(std::lround(size_px)))).font->text_width(text);
}

void Renderer::draw_text(const std::string& text, double x, double y, double size_px, Rgb color, TextAlign align,
                         const Viewport& target, bool halo) {
    Impl& m = *impl_;
    GlApi& gl = m.gl;
    GlStateGuard guard(gl);
    Impl::Atlas& a = m.atlas(std::max(6, static_cast<int>(std::lround(size_px))));
    float w = a.font->text_width(text);
    float x0 = static_cast<float>(x);
    if (align == TextAlign::Center) x0 -= 0.5f * w;
    if (align == TextAlign::Right) x0 -= w;
    x0 = std::round(x0);
    float y0 = std::round(static_cast<float>(y));
    std::vector<float> v;
    for (const GlyphQuad& q : a.font->layout(text, x0, y0)) {
        const float quad[6][4] = {{q.x0, q.y0, q.u0, q.v0}, {q.x1, q.y0, q.u1, q.v0}, {q.x0, q.y1, q.u0, q.v1},
                                  {q.x1, q.y0, q.u1, q.v0}, {q.x1, q.y1, q.u1, q.v1}, {q.x0, q.y1, q.u0, q.v1}};
        for (auto& c : quad) v.insert(v.end(), c, c + 4);
    }
    if (v.empty()) return;
    gl.Viewport(target.x, target.y, target.width, target.height);
    gl.Disable(GL_DEPTH_TEST);
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(target.x, target.y, target.width, target.height);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    gl.Enable(GL_BLEND);
    gl.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    m.text->use();
    m.text->set("u_viewport_size", static_cast<float>(target.width), static_cast<float>(target.height));
    m.text->set("u_color", color.r, color.g, color.b, 1.0f);
    m.text->set("u_halo", 1.0f, 1.0f, 1.0f, halo ? 0.85f : 0.0f);
    m.text->set("u_texel", 1.0f / a.font->width(), 1.0f / a.font->height());
    m.text->set("u_atlas", 0);
    m.text->check_ready();
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, a.texture);
    gl.BindSampler(0, 0);
    gl.BindVertexArray(m.text_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, m.text_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(v.size() / 4));
}

}  // namespace rosemotion::render
