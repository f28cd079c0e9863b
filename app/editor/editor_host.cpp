#include "editor/editor_host.hpp"

#include "editor/damage.hpp"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <cstdlib>
#include <cstring>

namespace rosemotion::editor {

EditorHost::EditorHost() = default;
EditorHost::~EditorHost() = default;

void EditorHost::release_canvas() { partial_.reset(); }

long EditorHost::damage_pixels() const {
    return partial_ ? partial_->last_damage_pixels() : static_cast<long>(width()) * height();
}

void EditorHost::render_frame(const std::function<bool(ImTextureID)>& texture_changed) {
    const render::GlApi& g = gl();
    if (!partial_) partial_ = std::make_unique<PartialRenderer>(g, keeps_frame());
    const ImTextureID font = ImGui::GetIO().Fonts->TexID;
    auto changed = [&](ImTextureID t) { return t != font && (!texture_changed || texture_changed(t)); };
    partial_->render(width(), height(), changed, !partial_on_);
    if (partial_->last_damage_pixels() > 0) finish_frame();  // else the picture is the last one
}

render::Image EditorHost::read_frame() const {
    const render::GlApi& g = gl();
    render::Image img(width(), height());
    GLint prev_read = 0, prev_pack = 4;
    g.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &prev_read);
    g.GetIntegerv(GL_PACK_ALIGNMENT, &prev_pack);
    g.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    g.PixelStorei(GL_PACK_ALIGNMENT, 1);
    g.ReadPixels(0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
    g.PixelStorei(GL_PACK_ALIGNMENT, prev_pack);
    g.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(prev_read));
    // GL rows start at the bottom; images at the top.
    const std::size_t row = static_cast<std::size_t>(img.width) * 4;
    std::vector<unsigned char> tmp(row);
    for (int y = 0; y < img.height / 2; ++y) {
        unsigned char* a = img.pixel(0, y);
        unsigned char* b = img.pixel(0, img.height - 1 - y);
        std::memcpy(tmp.data(), a, row);
        std::memcpy(a, b, row);
        std::memcpy(b, tmp.data(), row);
    }
    for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
    return img;
}

bool display_available() {
    const char* x = std::getenv("DISPLAY");
    const char* w = std::getenv("WAYLAND_DISPLAY");
    return (x && *x) || (w && *w);
}

}  // namespace rosemotion::editor
