// Saves and restores the GL state the renderer shares with Dear ImGui's
// OpenGL3 backend (and a caller's framebuffer setup), RAII.
#pragma once

#include "render/gl_api.hpp"

namespace rosemotion::render {

class GlStateGuard {
public:
    explicit GlStateGuard(const GlApi& gl);
    ~GlStateGuard();
    GlStateGuard(const GlStateGuard&) = delete;
    GlStateGuard& operator=(const GlStateGuard&) = delete;

    GLint draw_framebuffer() const { return draw_fb_; }

private:
    const GlApi& gl_;
    GLint active_texture_ = 0, program_ = 0, texture_ = 0, sampler_ = 0, array_buffer_ = 0, vao_ = 0;
    GLint draw_fb_ = 0, read_fb_ = 0, renderbuffer_ = 0;
    GLint polygon_mode_[2] = {0, 0}, viewport_[4] = {0, 0, 0, 0}, scissor_[4] = {0, 0, 0, 0};
    GLint blend_src_rgb_ = 0, blend_dst_rgb_ = 0, blend_src_a_ = 0, blend_dst_a_ = 0, blend_eq_rgb_ = 0,
          blend_eq_a_ = 0;
    GLfloat blend_color_[4] = {0, 0, 0, 0}, clear_color_[4] = {0, 0, 0, 0};
    GLfloat clear_depth_ = 1;
    GLint depth_func_ = 0, unpack_alignment_ = 4;
    GLboolean depth_mask_ = GL_TRUE, color_mask_[4] = {GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE};
    GLboolean blend_ = 0, cull_ = 0, depth_test_ = 0, stencil_ = 0, scissor_test_ = 0, restart_ = 0, a2c_ = 0,
              multisample_ = 0;
};

}  // namespace rosemotion::render
