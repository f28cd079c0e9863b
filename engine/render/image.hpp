// RGBA8 images, PNG encoding/decoding (Debian libpng) and the image
// comparison the baseline tests use.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rosemotion::render {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  ///< width*height*4, top row first

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}
    std::uint8_t* pixel(int x, int y) { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
    const std::uint8_t* pixel(int x, int y) const {
        return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
    }
};

/// PNG bytes of an image, written as 8-bit RGB (alpha dropped). `level` is
/// the zlib level (1 = fastest; the default favours speed, the pictures are
/// mostly flat). No time stamp or other varying chunk: same pixels, same bytes.
std::string encode_png(const Image& image, int level = 2);
/// Decodes a PNG file's bytes to RGBA8. Throws InputError naming `name`.
Image decode_png(const std::string& bytes, const std::string& name);
Image read_png(const std::string& path);
/// encode_png + write_file_atomic.
void write_png(const std::string& path, const Image& image, int level = 2);

/// How two images of the same size differ. A pixel differs when any of its
/// R, G, B channels differs by more than `threshold` (0..255).
struct ImageDiff {
    bool same_size = false;
    std::int64_t pixels = 0;     ///< pixels compared
    std::int64_t differing = 0;  ///< pixels above the threshold
    int max_channel_diff = 0;
    double mean_abs_diff = 0;  ///< over all RGB channels
    Image visual;              ///< the actual image greyed, differing pixels in magenta
    double differing_fraction() const { return pixels ? static_cast<double>(differing) / pixels : 1.0; }
};
ImageDiff compare_images(const Image& expected, const Image& actual, int threshold);

}  // namespace rosemotion::render
