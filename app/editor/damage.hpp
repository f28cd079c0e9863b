// Partial redraw of the editor's window: only the parts of the picture that
// changed since the last frame are drawn again.
//
// Why: on a software rasteriser (llvmpipe, the headless host and any
// machine without a GPU) filling 1280x720 pixels with ImGui's blended,
// textured triangles costs most of a UI frame, while between two frames
// usually only the playhead, a few numbers and the 3D viewport change.
//
// How: the UI is drawn into a persistent colour target (a "canvas" FBO of
// the window's size) that is copied to the window each frame (in the
// headless host, whose OSMesa buffer keeps its pixels, into that buffer). Each frame's
// ImGui draw data is compared with the last frame's, draw list by draw
// list (lists are matched by position and owner window; a change of the
// window order redraws everything): the common prefix and suffix of each
// list's triangle sequence (a triangle's identity: its three vertices,
// texture and clip rectangle) are unchanged; every triangle between them,
// old or new, marks its bounding box as damaged, as does every triangle of
// a texture whose content changed (the 3D viewport's, when it was redrawn).
// The damage is gathered on 16-pixel tiles and turned into disjoint
// rectangles; each is cleared and the draw data is drawn clipped to it:
// of each command only the triangles whose box meets the rectangle, and
// nothing that an opaque FramebufferImage drawn later covers there. A pixel outside the damage is covered by the same triangles in the
// same order as in the last frame, so the picture equals a full redraw
// (tests/ui_damage.cpp checks this pixel for pixel).
#pragma once

#include "render/gl_api.hpp"

#include <imgui.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace rosemotion::editor {

/// An opaque picture of a framebuffer shown in the window (the 3D viewport,
/// the live view): instead of a textured quad that ImGui draws over the
/// window's background, a command of the draw list that copies the
/// framebuffer's pixels into the window (glBlitFramebuffer, clipped to the
/// command's clip rectangle). On a software rasteriser a copy costs a small
/// part of blending a textured quad, and the layers under the picture are
/// skipped where it covers the damage (PartialRenderer). The picture's
/// pixels must be opaque (alpha 1) and the framebuffer must be `size` pixels.
struct FramebufferImage {
    const render::GlApi* gl = nullptr;
    GLuint framebuffer = 0;         ///< read from (its colour attachment 0)
    ImTextureID texture = nullptr;  ///< its colour texture: the damage follows its changes
    ImVec2 pos, size;               ///< window pixels (top-left origin), whole numbers
};

/// Adds `image` to `list` at the current point of its drawing order. The
/// image must stay alive until the frame is rendered.
void add_framebuffer_image(ImDrawList& list, const FramebufferImage& image);

/// What a stretch of drawing added to a draw list, kept to be drawn again
/// in a later frame exactly as it was (same vertices, textures and clip
/// rectangles, so the damage tracker sees nothing changed there and that
/// part of the window is not drawn again). The curves panel keeps its plot
/// this way while a new solve is under way.
class DrawListSnapshot {
public:
    /// Marks where the stretch starts (before drawing it into `list`); what
    /// is kept stays until the next end().
    void begin(const ImDrawList& list);
    /// Keeps everything `list` got since begin() (instead of what was kept).
    void end(const ImDrawList& list);
    /// Adds the kept stretch to `list` (the current clip rectangle and
    /// texture are restored afterwards).
    void replay(ImDrawList& list) const;
    bool empty() const { return parts_.empty(); }
    void clear() { parts_.clear(); }

private:
    struct Part {
        ImVec4 clip;
        ImTextureID texture = nullptr;
        std::vector<ImDrawVert> vertices;
        std::vector<unsigned> indices;  // into vertices
    };
    std::vector<Part> parts_;
    int start_idx_ = 0;
};

/// A rectangle in window pixels (top-left origin), x0 <= x < x1.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    long area() const { return static_cast<long>(x1 - x0) * (y1 - y0); }
};

/// Finds what changed between consecutive frames' draw data.
class DamageTracker {
public:
    /// Whether a texture's content changed since the last frame.
    using TextureChanged = std::function<bool(ImTextureID)>;
    /// The disjoint rectangles of `width` x `height` to draw again for
    /// `data` (empty: nothing changed). Triangles of a texture for which
    /// `texture_changed` is true are damaged; `full` forces the whole
    /// window (first frame, new size, a lost canvas).
    std::vector<PixelRect> update(const ImDrawData& data, int width, int height, const TextureChanged& texture_changed,
                                  bool full);

private:
    friend class PartialRenderer;  // draws each command's triangles that meet a damaged rectangle
    struct Tri {
        std::uint64_t hash;
        float x0, y0, x1, y1;  // bounding box clipped to the command's clip rect
    };
    struct List {
        const char* owner = nullptr;
        std::vector<Tri> tris;
    };
    std::vector<List> last_;
};

/// The editor's window picture: a persistent canvas drawn partially
/// (DamageTracker) and copied to the bound window framebuffer.
class PartialRenderer {
public:
    /// `direct`: the window's framebuffer keeps its pixels between frames
    /// (OSMesa's buffer): it is drawn into directly, without a canvas.
    PartialRenderer(const render::GlApi& gl, bool direct) : gl_(gl), direct_(direct) {}
    ~PartialRenderer();
    PartialRenderer(const PartialRenderer&) = delete;
    PartialRenderer& operator=(const PartialRenderer&) = delete;
    /// Draws ImGui's current draw data (after ImGui::Render) into the canvas
    /// where it changed and copies the canvas to framebuffer 0.
    /// `texture_changed` as for DamageTracker::update; `full` redraws all.
    void render(int width, int height, const DamageTracker::TextureChanged& texture_changed, bool full);
    /// Pixels drawn again in the last frame (tests, benchmarks).
    long last_damage_pixels() const { return damage_px_; }
    /// Indices given to the rasteriser in the last frame, and the frame's
    /// whole draw data's (tests: a damaged rectangle draws only the
    /// triangles that meet it).
    long last_indices_drawn() const { return indices_drawn_; }
    long last_indices_total() const { return indices_total_; }

private:
    void resize(int width, int height);
    void draw_clipped(ImDrawData& data, const std::vector<PixelRect>& rects);
    struct Cover {  // an opaque FramebufferImage: its command and its visible box
        int list, cmd;
        float x0, y0, x1, y1;
    };
    static std::vector<PixelRect> split_at_covers(const ImDrawData& data, const std::vector<PixelRect>& rects,
                                                  std::vector<Cover>& covers);
    const render::GlApi& gl_;
    DamageTracker tracker_;
    GLuint fbo_ = 0, color_ = 0;
    int width_ = 0, height_ = 0;
    long damage_px_ = 0, indices_drawn_ = 0, indices_total_ = 0;
    bool direct_ = false;
};

}  // namespace rosemotion::editor
