#include "editor/damage.hpp"

#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rosemotion::editor {

namespace {

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    return h * 0xff51afd7ed558ccdull;
}

std::uint64_t bits(float f) {
    std::uint32_t u = 0;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

std::uint64_t vertex_hash(std::uint64_t h, const ImDrawVert& v) {
    h = mix(h, bits(v.pos.x) | bits(v.pos.y) << 32);
    h = mix(h, bits(v.uv.x) | bits(v.uv.y) << 32);
    return mix(h, v.col);
}

// The tiles a set of boxes covers, turned into disjoint rectangles: runs of
// marked tiles per tile row, merged with the run of the row above when it
// spans the same columns.
std::vector<PixelRect> tile_rects(const std::vector<unsigned char>& mark, int cols, int rows, int tile, int width,
                                  int height) {
    std::vector<PixelRect> done, open;
    for (int r = 0; r < rows; ++r) {
        std::vector<PixelRect> next;
        for (int c = 0; c < cols;) {
            if (!mark[static_cast<std::size_t>(r * cols + c)]) {
                ++c;
                continue;
            }
            int e = c;
            while (e < cols && mark[static_cast<std::size_t>(r * cols + e)]) ++e;
            PixelRect run{c * tile, r * tile, std::min(width, e * tile), std::min(height, (r + 1) * tile)};
            auto it = std::find_if(open.begin(), open.end(),
                                   [&](const PixelRect& o) { return o.x0 == run.x0 && o.x1 == run.x1; });
            if (it != open.end()) {
                run.y0 = it->y0;
                open.erase(it);
            }
            next.push_back(run);
            c = e;
        }
        done.insert(done.end(), open.begin(), open.end());
        open = std::move(next);
    }
    done.insert(done.end(), open.begin(), open.end());
    return done;
}

// Copies a FramebufferImage into the bound draw framebuffer, clipped to the
// command's clip rectangle (ImGui's backend sets no scissor for callbacks;
// its viewport is the whole framebuffer).
void blit_image(const ImDrawList*, const ImDrawCmd* cmd) {
    const auto& img = *static_cast<const FramebufferImage*>(cmd->UserCallbackData);
    const render::GlApi& gl = *img.gl;
    const ImDrawData* data = ImGui::GetDrawData();
    const ImVec2 off = data ? data->DisplayPos : ImVec2(0, 0);
    GLint vp[4] = {0, 0, 0, 0};
    gl.GetIntegerv(GL_VIEWPORT, vp);
    const int fb_h = vp[3];
    const float x0 = std::max(cmd->ClipRect.x - off.x, img.pos.x), y0 = std::max(cmd->ClipRect.y - off.y, img.pos.y);
    const float x1 = std::min(cmd->ClipRect.z - off.x, img.pos.x + img.size.x);
    const float y1 = std::min(cmd->ClipRect.w - off.y, img.pos.y + img.size.y);
    if (x1 <= x0 || y1 <= y0) return;
    const int sx0 = static_cast<int>(std::floor(x0)), sy0 = static_cast<int>(std::floor(y0));
    const int sx1 = static_cast<int>(std::ceil(x1)), sy1 = static_cast<int>(std::ceil(y1));
    GLint read = 0;
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
    const GLboolean scissor = gl.IsEnabled(GL_SCISSOR_TEST);
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(sx0, fb_h - sy1, sx1 - sx0, sy1 - sy0);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, img.framebuffer);
    const int w = static_cast<int>(img.size.x), h = static_cast<int>(img.size.y);
    const int dx = static_cast<int>(img.pos.x), dy = fb_h - static_cast<int>(img.pos.y) - h;
    // Both are bottom-up: the framebuffer's first row is the picture's bottom.
    gl.BlitFramebuffer(0, 0, w, h, dx, dy, dx + w, dy + h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read));
    if (!scissor) gl.Disable(GL_SCISSOR_TEST);
}

const FramebufferImage* image_of(const ImDrawCmd& cmd) {
    return cmd.UserCallback == &blit_image ? static_cast<const FramebufferImage*>(cmd.UserCallbackData) : nullptr;
}

// Between the common prefix and suffix of a list's triangles (a: the last
// frame's, b: this frame's, [i, ea) and [j, eb)): an order-preserving match
// of equal triangles, resynchronised after each difference within a window
// of kResync triangles (a value that changed, text that grew, something
// inserted or removed); only the triangles left unmatched are damaged. Two
// changes far apart in one window's list (a status line and a plot below
// it) no longer damage everything between them. Any order-preserving match
// is exact: a pixel outside the damage is covered by matched triangles only,
// in the same order.
template <class Tri, class Damage>
void damage_middle(const std::vector<Tri>& a, const std::vector<Tri>& b, std::size_t i, std::size_t ea, std::size_t eb,
                   const Damage& damage) {
    constexpr std::size_t kResync = 256;
    std::size_t j = i;
    while (i < ea && j < eb) {
        if (a[i].hash == b[j].hash) {
            ++i, ++j;
            continue;
        }
        std::size_t di = 0, dj = 0;  // what is skipped before the next match
        bool found = false;
        for (std::size_t k = 1; k <= kResync && !found; ++k) {
            if (i + k < ea && j + k < eb && a[i + k].hash == b[j + k].hash)
                di = dj = k, found = true;  // k triangles replaced
            else if (i + k < ea && a[i + k].hash == b[j].hash)
                di = k, found = true;  // k removed
            else if (j + k < eb && a[i].hash == b[j + k].hash)
                dj = k, found = true;  // k inserted
        }
        if (!found) break;
        for (std::size_t k = 0; k < di; ++k) damage(a[i + k]);
        for (std::size_t k = 0; k < dj; ++k) damage(b[j + k]);
        i += di, j += dj;
    }
    for (; i < ea; ++i) damage(a[i]);
    for (; j < eb; ++j) damage(b[j]);
}

}  // namespace

void add_framebuffer_image(ImDrawList& list, const FramebufferImage& image) {
    list.AddCallback(&blit_image, const_cast<FramebufferImage*>(&image));
}

std::vector<PixelRect> DamageTracker::update(const ImDrawData& data, int width, int height,
                                             const TextureChanged& texture_changed, bool full) {
    // This frame's triangles per list.
    std::vector<List> now(static_cast<std::size_t>(data.CmdListsCount));
    std::vector<std::pair<std::size_t, std::size_t>> tex_damage;  // (list, triangle) of changed textures
    for (int l = 0; l < data.CmdListsCount; ++l) {
        const ImDrawList& dl = *data.CmdLists[l];
        List& out = now[static_cast<std::size_t>(l)];
        out.owner = dl._OwnerName;
        out.tris.reserve(static_cast<std::size_t>(dl.IdxBuffer.Size / 3));
        for (const ImDrawCmd& cmd : dl.CmdBuffer) {
            const ImVec4 c = cmd.ClipRect;
            if (const FramebufferImage* img = image_of(cmd)) {  // one rectangle, as a triangle's box
                std::uint64_t h = mix(mix(7, img->framebuffer), bits(img->pos.x) | bits(img->pos.y) << 32);
                h = mix(mix(h, bits(img->size.x) | bits(img->size.y) << 32), bits(c.x) | bits(c.y) << 32);
                h = mix(h, bits(c.z) | bits(c.w) << 32);
                out.tris.push_back({h, std::max(img->pos.x, c.x), std::max(img->pos.y, c.y),
                                    std::min(img->pos.x + img->size.x, c.z), std::min(img->pos.y + img->size.y, c.w)});
                if (texture_changed && texture_changed(img->texture))
                    tex_damage.push_back({static_cast<std::size_t>(l), out.tris.size() - 1});
                continue;
            }
            if (cmd.UserCallback) full = true;  // not drawn by vertices: no way to tell
            std::uint64_t base =
                mix(mix(mix(1, reinterpret_cast<std::uintptr_t>(cmd.TextureId)), bits(c.x) | bits(c.y) << 32),
                    bits(c.z) | bits(c.w) << 32);
            const bool changed = cmd.TextureId && texture_changed && texture_changed(cmd.TextureId);
            for (unsigned i = 0; i + 2 < cmd.ElemCount; i += 3) {
                std::uint64_t h = base;
                float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
                for (unsigned k = 0; k < 3; ++k) {
                    const ImDrawVert& v = dl.VtxBuffer[static_cast<int>(
                        cmd.VtxOffset + dl.IdxBuffer[static_cast<int>(cmd.IdxOffset + i + k)])];
                    h = vertex_hash(h, v);
                    x0 = std::min(x0, v.pos.x), y0 = std::min(y0, v.pos.y);
                    x1 = std::max(x1, v.pos.x), y1 = std::max(y1, v.pos.y);
                }
                out.tris.push_back({h, std::max(x0, c.x), std::max(y0, c.y), std::min(x1, c.z), std::min(y1, c.w)});
                if (changed) tex_damage.push_back({static_cast<std::size_t>(l), out.tris.size() - 1});
            }
        }
    }
    if (now.size() != last_.size()) full = true;
    for (std::size_t l = 0; !full && l < now.size(); ++l)
        if (now[l].owner != last_[l].owner &&
            (!now[l].owner || !last_[l].owner || std::strcmp(now[l].owner, last_[l].owner) != 0))
            full = true;
    std::swap(last_, now);  // now: the last frame's
    if (full) return {{0, 0, width, height}};

    constexpr int kTile = 16;
    const int cols = (width + kTile - 1) / kTile, rows = (height + kTile - 1) / kTile;
    std::vector<unsigned char> mark(static_cast<std::size_t>(cols * rows), 0);
    bool any = false;
    auto damage = [&](const Tri& t) {
        // One pixel of margin: ImGui's anti-aliased fringes reach half a pixel out.
        const int c0 = std::max(0, static_cast<int>(std::floor(t.x0 - 1)) / kTile);
        const int r0 = std::max(0, static_cast<int>(std::floor(t.y0 - 1)) / kTile);
        const int c1 = std::min(cols - 1, static_cast<int>(std::ceil(t.x1 + 1)) / kTile);
        const int r1 = std::min(rows - 1, static_cast<int>(std::ceil(t.y1 + 1)) / kTile);
        if (t.x1 <= t.x0 || t.y1 <= t.y0 || c0 > c1 || r0 > r1) return;  // clipped away
        any = true;
        for (int r = r0; r <= r1; ++r) std::fill(mark.begin() + r * cols + c0, mark.begin() + r * cols + c1 + 1, 1);
    };
    for (std::size_t l = 0; l < last_.size(); ++l) {
        const std::vector<Tri>& a = now[l].tris;  // last frame
        const std::vector<Tri>& b = last_[l].tris;
        std::size_t p = 0, s = 0;
        while (p < a.size() && p < b.size() && a[p].hash == b[p].hash) ++p;
        while (s + p < a.size() && s + p < b.size() && a[a.size() - 1 - s].hash == b[b.size() - 1 - s].hash) ++s;
        damage_middle(a, b, p, a.size() - s, b.size() - s, damage);
    }
    for (auto [l, i] : tex_damage) damage(last_[l].tris[i]);
    if (!any) return {};
    // Each rectangle costs a draw call per command that meets it (of its
    // triangles only those that meet it): coarser tiles only when many remain.
    for (int scale = 1;; scale *= 2) {
        const int tile = kTile * scale, tc = (width + tile - 1) / tile, tr = (height + tile - 1) / tile;
        std::vector<unsigned char> m(static_cast<std::size_t>(tc * tr), 0);
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c)
                if (mark[static_cast<std::size_t>(r * cols + c)])
                    m[static_cast<std::size_t>(r / scale * tc + c / scale)] = 1;
        std::vector<PixelRect> rects = tile_rects(m, tc, tr, tile, width, height);
        if (rects.size() <= 40 || tile >= std::max(width, height)) return rects;
    }
}

// ---- DrawListSnapshot -------------------------------------------------------------------

void DrawListSnapshot::begin(const ImDrawList& list) { start_idx_ = list.IdxBuffer.Size; }

// The commands' index ranges are consecutive in IdxBuffer: each command's
// part after start_idx_ is kept with the vertices it refers to.
void DrawListSnapshot::end(const ImDrawList& list) {
    parts_.clear();
    for (const ImDrawCmd& cmd : list.CmdBuffer) {
        if (cmd.UserCallback) continue;
        const unsigned first = std::max(cmd.IdxOffset, static_cast<unsigned>(start_idx_));
        const unsigned last = cmd.IdxOffset + cmd.ElemCount;
        if (last <= first) continue;
        Part p;
        p.clip = cmd.ClipRect;
        p.texture = cmd.TextureId;
        unsigned lo = ~0u, hi = 0;
        for (unsigned i = first; i < last; ++i) {
            const unsigned v = cmd.VtxOffset + list.IdxBuffer[static_cast<int>(i)];
            lo = std::min(lo, v), hi = std::max(hi, v);
        }
        p.vertices.assign(list.VtxBuffer.Data + lo, list.VtxBuffer.Data + hi + 1);
        p.indices.reserve(last - first);
        for (unsigned i = first; i < last; ++i)
            p.indices.push_back(cmd.VtxOffset + list.IdxBuffer[static_cast<int>(i)] - lo);
        parts_.push_back(std::move(p));
    }
}

void DrawListSnapshot::replay(ImDrawList& list) const {
    for (const Part& p : parts_) {
        list.PushClipRect(ImVec2(p.clip.x, p.clip.y), ImVec2(p.clip.z, p.clip.w), false);
        list.PushTextureID(p.texture);
        list.PrimReserve(static_cast<int>(p.indices.size()), static_cast<int>(p.vertices.size()));
        const unsigned base = list._VtxCurrentIdx;
        std::copy(p.vertices.begin(), p.vertices.end(), list._VtxWritePtr);
        for (std::size_t i = 0; i < p.indices.size(); ++i)
            list._IdxWritePtr[i] = static_cast<ImDrawIdx>(base + p.indices[i]);
        list._VtxWritePtr += p.vertices.size();
        list._IdxWritePtr += p.indices.size();
        list._VtxCurrentIdx += static_cast<unsigned>(p.vertices.size());
        list.PopTextureID();
        list.PopClipRect();
    }
}

// ---- PartialRenderer ---------------------------------------------------------------------

PartialRenderer::~PartialRenderer() {
    if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
    if (color_) gl_.DeleteTextures(1, &color_);
}

void PartialRenderer::resize(int width, int height) {
    if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
    if (color_) gl_.DeleteTextures(1, &color_);
    fbo_ = color_ = 0;
    gl_.GenTextures(1, &color_);
    gl_.BindTexture(GL_TEXTURE_2D, color_);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.GenFramebuffers(1, &fbo_);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("the editor's " + std::to_string(width) + "x" + std::to_string(height) +
                                 " window canvas is incomplete");
    width_ = width;
    height_ = height;
}

// Where an opaque FramebufferImage covers a whole rectangle, what is drawn
// before it there is hidden (the window's background under the viewport):
// the covers, and each rectangle split at their edges so that its part
// inside a cover is one rectangle.
std::vector<PixelRect> PartialRenderer::split_at_covers(const ImDrawData& data, const std::vector<PixelRect>& rects,
                                                        std::vector<Cover>& covers) {
    const ImVec2 off = data.DisplayPos;
    for (int l = 0; l < data.CmdListsCount; ++l)
        for (int i = 0; i < data.CmdLists[l]->CmdBuffer.Size; ++i) {
            const ImDrawCmd& cmd = data.CmdLists[l]->CmdBuffer[i];
            if (const FramebufferImage* img = image_of(cmd))
                covers.push_back({l, i, std::max(img->pos.x, cmd.ClipRect.x - off.x),
                                  std::max(img->pos.y, cmd.ClipRect.y - off.y),
                                  std::min(img->pos.x + img->size.x, cmd.ClipRect.z - off.x),
                                  std::min(img->pos.y + img->size.y, cmd.ClipRect.w - off.y)});
        }
    std::vector<PixelRect> parts = rects;
    for (const Cover& c : covers) {
        const PixelRect in{static_cast<int>(std::ceil(c.x0)), static_cast<int>(std::ceil(c.y0)),
                           static_cast<int>(std::floor(c.x1)), static_cast<int>(std::floor(c.y1))};
        std::vector<PixelRect> next;
        for (const PixelRect& r : parts) {
            const PixelRect m{std::max(r.x0, in.x0), std::max(r.y0, in.y0), std::min(r.x1, in.x1),
                              std::min(r.y1, in.y1)};
            if (m.x1 <= m.x0 || m.y1 <= m.y0) {
                next.push_back(r);
                continue;
            }
            if (r.y0 < m.y0) next.push_back({r.x0, r.y0, r.x1, m.y0});  // above
            if (m.y1 < r.y1) next.push_back({r.x0, m.y1, r.x1, r.y1});  // below
            if (r.x0 < m.x0) next.push_back({r.x0, m.y0, m.x0, m.y1});  // left
            if (m.x1 < r.x1) next.push_back({m.x1, m.y0, r.x1, m.y1});  // right
            next.push_back(m);
        }
        parts = std::move(next);
    }
    return parts;
}

// Each rectangle is cleared, then the draw data is drawn once with every
// command's clip rectangle cut to each rectangle it meets (the rectangles
// are disjoint, so no pixel is blended twice). The lists' command buffers
// are swapped for the cut ones while the backend draws, then swapped back.
void PartialRenderer::draw_clipped(ImDrawData& data, const std::vector<PixelRect>& rects) {
    gl_.Enable(GL_SCISSOR_TEST);
    gl_.ClearColor(0, 0, 0, 1);
    for (const PixelRect& r : rects) {
        gl_.Scissor(r.x0, height_ - r.y1, r.x1 - r.x0, r.y1 - r.y0);
        gl_.Clear(GL_COLOR_BUFFER_BIT);
    }
    gl_.Disable(GL_SCISSOR_TEST);
    std::vector<ImVector<ImDrawCmd>> cut(static_cast<std::size_t>(data.CmdListsCount));
    const ImVec2 off = data.DisplayPos;
    std::vector<Cover> covers;
    const std::vector<PixelRect> parts = split_at_covers(data, rects, covers);
    auto hidden = [&](int l, int i, const PixelRect& r) {
        for (const Cover& c : covers)
            if ((l < c.list || (l == c.list && i < c.cmd)) && r.x0 >= c.x0 && r.y0 >= c.y0 && r.x1 <= c.x1 &&
                r.y1 <= c.y1)
                return true;
        return false;
    };
    // Each (command, rectangle) pair draws only the command's triangles whose
    // box meets the rectangle (the tracker's boxes of this frame, one pixel
    // of margin for anti-aliased fringes): a software rasteriser sets up every
    // triangle it is given, also those the scissor then throws away.
    std::vector<ImVector<ImDrawIdx>> idx(static_cast<std::size_t>(data.CmdListsCount));
    indices_drawn_ = indices_total_ = 0;
    for (int l = 0; l < data.CmdListsCount; ++l) {
        ImDrawList& dl = *data.CmdLists[l];
        ImVector<ImDrawCmd>& out = cut[static_cast<std::size_t>(l)];
        ImVector<ImDrawIdx>& ix = idx[static_cast<std::size_t>(l)];
        const std::vector<DamageTracker::Tri>* boxes = static_cast<std::size_t>(l) < tracker_.last_.size()
                                                           ? &tracker_.last_[static_cast<std::size_t>(l)].tris
                                                           : nullptr;
        std::size_t first_tri = 0;  // the command's first triangle in `boxes`
        for (int i = 0; i < dl.CmdBuffer.Size; ++i) {
            const ImDrawCmd& cmd = dl.CmdBuffer[i];
            const bool image = image_of(cmd) != nullptr;
            const std::size_t tris = image ? 1 : cmd.UserCallback ? 0 : cmd.ElemCount / 3;
            const bool have_boxes = boxes && first_tri + tris <= boxes->size() && !cmd.UserCallback;
            for (const PixelRect& r : parts) {
                if (hidden(l, i, r)) continue;
                ImDrawCmd c = cmd;
                c.ClipRect.x = std::max(c.ClipRect.x, static_cast<float>(r.x0) + off.x);
                c.ClipRect.y = std::max(c.ClipRect.y, static_cast<float>(r.y0) + off.y);
                c.ClipRect.z = std::min(c.ClipRect.z, static_cast<float>(r.x1) + off.x);
                c.ClipRect.w = std::min(c.ClipRect.w, static_cast<float>(r.y1) + off.y);
                if (c.ClipRect.z <= c.ClipRect.x || c.ClipRect.w <= c.ClipRect.y) continue;
                if (have_boxes) {
                    c.IdxOffset = static_cast<unsigned>(ix.Size);
                    for (std::size_t t = 0; t < tris; ++t) {
                        const DamageTracker::Tri& b = (*boxes)[first_tri + t];
                        if (b.x1 + 1 < static_cast<float>(r.x0) || b.x0 - 1 > static_cast<float>(r.x1) ||
                            b.y1 + 1 < static_cast<float>(r.y0) || b.y0 - 1 > static_cast<float>(r.y1))
                            continue;
                        for (unsigned k = 0; k < 3; ++k)
                            ix.push_back(dl.IdxBuffer[static_cast<int>(cmd.IdxOffset + 3 * t + k)]);
                    }
                    c.ElemCount = static_cast<unsigned>(ix.Size) - c.IdxOffset;
                    if (c.ElemCount == 0) continue;
                } else if (!cmd.UserCallback) {
                    c.IdxOffset = static_cast<unsigned>(ix.Size);
                    for (unsigned k = 0; k < cmd.ElemCount; ++k)
                        ix.push_back(dl.IdxBuffer[static_cast<int>(cmd.IdxOffset + k)]);
                }
                out.push_back(c);
            }
            first_tri += tris;
        }
        indices_total_ += dl.IdxBuffer.Size;
        indices_drawn_ += ix.Size;
        dl.CmdBuffer.swap(out);
        dl.IdxBuffer.swap(ix);
    }
    ImGui_ImplOpenGL3_RenderDrawData(&data);
    for (int l = 0; l < data.CmdListsCount; ++l) {
        data.CmdLists[l]->CmdBuffer.swap(cut[static_cast<std::size_t>(l)]);
        data.CmdLists[l]->IdxBuffer.swap(idx[static_cast<std::size_t>(l)]);
    }
}

void PartialRenderer::render(int width, int height, const DamageTracker::TextureChanged& texture_changed, bool full) {
    ImDrawData* data = ImGui::GetDrawData();
    GLint prev_tex = 0;
    gl_.GetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
    if (width != width_ || height != height_ || (!direct_ && !fbo_)) {
        if (!direct_) resize(width, height);
        width_ = width;
        height_ = height;
        full = true;
    }
    gl_.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(prev_tex));
    const std::vector<PixelRect> rects = tracker_.update(*data, width, height, texture_changed, full);
    damage_px_ = indices_drawn_ = 0;
    for (const PixelRect& r : rects) damage_px_ += r.area();
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);  // 0 when direct
    gl_.Viewport(0, 0, width, height);
    if (!rects.empty()) draw_clipped(*data, rects);
    if (direct_) return;
    // The whole canvas to the window (its picture is whole in every frame).
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    gl_.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace rosemotion::editor
