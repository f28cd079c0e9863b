// Helpers of the render tier: image baselines (F3D style) and a headless GL.
//
// Baselines: tests/baselines/<test name>.png, drawn at a small fixed size.
// A picture matches when at most 0.3 % of its pixels differ by more than 24
// (of 255) in any of R, G, B and the mean absolute difference over all
// channels is at most 0.6. llvmpipe draws the same pixels every run on one
// machine; the tolerance absorbs what another CPU (other SIMD paths, FMA) or
// a Mesa point release changes along silhouettes and glyph edges.
// On a mismatch the actual picture and a diff (differing pixels magenta)
// are written to <build>/test-images/ and both paths are printed.
// To accept new pictures: ROSEMOTION_ACCEPT_IMAGES=1 ctest -L render (or
// run build/tests/test_render), then look at them and commit tests/baselines.
#pragma once

#include "render/context.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "util/io_util.hpp"

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

namespace rendertest {

constexpr int kChannelThreshold = 24;
constexpr double kMaxDifferingFraction = 0.003;
constexpr double kMaxMeanAbsDiff = 0.6;

struct CheckResult {
    bool ok = false;
    std::string message;
};

inline CheckResult check_baseline(const std::string& name, const rosemotion::render::Image& actual) {
    namespace fs = std::filesystem;
    using namespace rosemotion::render;
    const std::string baseline = std::string(ROSEMOTION_BASELINES) + "/" + name + ".png";
    const fs::path out_dir = ROSEMOTION_IMAGE_OUT;
    fs::create_directories(out_dir);
    const std::string actual_path = (out_dir / (name + ".actual.png")).string();
    const std::string diff_path = (out_dir / (name + ".diff.png")).string();
    const char* accept = std::getenv("ROSEMOTION_ACCEPT_IMAGES");
    if (accept && std::string(accept) == "1") {
        write_png(baseline, actual, 9);
        return {true, "accepted new baseline " + baseline};
    }
    if (!fs::exists(baseline)) {
        write_png(actual_path, actual, 9);
        return {false, "no baseline " + baseline + "; actual picture: " + actual_path +
                           " (look at it; accept with ROSEMOTION_ACCEPT_IMAGES=1)"};
    }
    Image expected = read_png(baseline);
    ImageDiff d = compare_images(expected, actual, kChannelThreshold);
    if (!d.same_size) {
        write_png(actual_path, actual, 9);
        return {false, "size differs from the baseline " + baseline + " (" + std::to_string(expected.width) + "x" +
                           std::to_string(expected.height) + " vs " + std::to_string(actual.width) + "x" +
                           std::to_string(actual.height) + "); actual: " + actual_path};
    }
    char stats[200];
    std::snprintf(stats, sizeof stats,
                  "%.3f %% of pixels differ by more than %d (limit %.1f %%), mean |diff| %.3f "
                  "(limit %.1f), max %d",
                  100 * d.differing_fraction(), kChannelThreshold, 100 * kMaxDifferingFraction, d.mean_abs_diff,
                  kMaxMeanAbsDiff, d.max_channel_diff);
    if (d.differing_fraction() <= kMaxDifferingFraction && d.mean_abs_diff <= kMaxMeanAbsDiff)
        return {true, name + ": " + stats};
    write_png(actual_path, actual, 9);
    write_png(diff_path, d.visual, 9);
    return {false, name + " does not match " + baseline + ": " + stats + "\n  actual: " + actual_path +
                       "\n  diff:   " + diff_path};
}

/// An OSMesa context, a renderer and an offscreen target, bound.
struct Headless {
    rosemotion::render::OsmesaContext context{1, 1};
    std::unique_ptr<rosemotion::render::Renderer> renderer;
    std::unique_ptr<rosemotion::render::OffscreenTarget> target;
    Headless(int w, int h, bool checking = false) {
        rosemotion::render::RendererOptions o;
        o.check_interface = checking;
        renderer = std::make_unique<rosemotion::render::Renderer>(context.proc_loader(), o);
        target = std::make_unique<rosemotion::render::OffscreenTarget>(renderer->gl(), w, h);
        target->bind();
    }
    rosemotion::render::Image grab() const {
        rosemotion::render::Image img;
        target->read(img);
        return img;
    }
};

}  // namespace rendertest
