#include "render/font.hpp"

#include <stb_truetype.h>

#include <cmath>
#include <stdexcept>

namespace rosemotion::render {

namespace {

// Code points baked: printable ASCII, then degree, micro, plus-minus, middle dot, en dash.
std::vector<int> baked_codepoints() {
    std::vector<int> cps;
    for (int c = 32; c < 127; ++c) cps.push_back(c);
    for (int c : {0xB0, 0xB5, 0xB1, 0xB7, 0x2013}) cps.push_back(c);
    return cps;
}

// Decodes UTF-8; invalid bytes become '?'.
std::vector<int> decode_utf8(const std::string& s) {
    std::vector<int> out;
    for (std::size_t i = 0; i < s.size();) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        int cp = '?', len = 1;
        if (c < 0x80)
            cp = c;
        else if ((c >> 5) == 6 && i + 1 < s.size()) {
            cp = ((c & 0x1F) << 6) | (s[i + 1] & 0x3F);
            len = 2;
        } else if ((c >> 4) == 14 && i + 2 < s.size()) {
            cp = ((c & 0x0F) << 12) | ((s[i + 1] & 0x3F) << 6) | (s[i + 2] & 0x3F);
            len = 3;
        }
        out.push_back(cp);
        i += static_cast<std::size_t>(len);
    }
    return out;
}

}  // namespace

FontAtlas::FontAtlas(int px) : pixel_height_(px), codepoints_(baked_codepoints()) {
    std::size_t size = 0;
    const unsigned char* ttf = embedded_font_data(size);
    stbtt_fontinfo info;
    if (!stbtt_InitFont(&info, ttf, stbtt_GetFontOffsetForIndex(ttf, 0)))
        throw std::runtime_error("the embedded font could not be read");
    float scale = stbtt_ScaleForPixelHeight(&info, static_cast<float>(px));
    int asc = 0, desc = 0, gap = 0;
    stbtt_GetFontVMetrics(&info, &asc, &desc, &gap);
    ascent_ = asc * scale;
    line_height_ = (asc - desc + gap) * scale;

    width_ = 512;
    height_ = px <= 24 ? 128 : (px <= 48 ? 256 : 512);
    packed_.assign(codepoints_.size() * sizeof(stbtt_packedchar), 0);
    for (;;) {
        pixels_.assign(static_cast<std::size_t>(width_) * height_, 0);
        stbtt_pack_context pc;
        if (!stbtt_PackBegin(&pc, pixels_.data(), width_, height_, 0, 1, nullptr))
            throw std::runtime_error("font atlas allocation failed");
        stbtt_PackSetOversampling(&pc, 2, 2);
        stbtt_pack_range range{};
        range.font_size = static_cast<float>(px);
        range.array_of_unicode_codepoints = codepoints_.data();
        range.num_chars = static_cast<int>(codepoints_.size());
        range.chardata_for_range = reinterpret_cast<stbtt_packedchar*>(packed_.data());
        int ok = stbtt_PackFontRanges(&pc, ttf, 0, &range, 1);
        stbtt_PackEnd(&pc);
        if (ok) break;
        if (height_ >= 4096) throw std::runtime_error("font size too large for the atlas");
        height_ *= 2;
    }
}

std::vector<GlyphQuad> FontAtlas::layout(const std::string& text, float x, float y) const {
    std::vector<GlyphQuad> quads;
    float cx = x, cy = y + ascent_;
    const auto* pc = reinterpret_cast<const stbtt_packedchar*>(packed_.data());
    for (int cp : decode_utf8(text)) {
        int idx = -1;
        for (std::size_t i = 0; i < codepoints_.size(); ++i)
            if (codepoints_[i] == cp) {
                idx = static_cast<int>(i);
                break;
            }
        if (idx < 0) idx = '?' - 32;
        stbtt_aligned_quad q;
        stbtt_GetPackedQuad(pc, width_, height_, idx, &cx, &cy, &q, 0);
        if (cp != ' ') quads.push_back({q.x0, q.y0, q.x1, q.y1, q.s0, q.t0, q.s1, q.t1});
    }
    return quads;
}

float FontAtlas::text_width(const std::string& text) const {
    const auto* pc = reinterpret_cast<const stbtt_packedchar*>(packed_.data());
    float w = 0;
    for (int cp : decode_utf8(text)) {
        int idx = -1;
        for (std::size_t i = 0; i < codepoints_.size(); ++i)
            if (codepoints_[i] == cp) {
                idx = static_cast<int>(i);
                break;
            }
        if (idx < 0) idx = '?' - 32;
        w += pc[idx].xadvance;
    }
    return w;
}

}  // namespace rosemotion::render
