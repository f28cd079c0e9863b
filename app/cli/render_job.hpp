// `rosemotion render`: one frame, a numbered series or a contact sheet of a
// recording, take or BVH, drawn headless (OSMesa) with the renderer.
#pragma once

#include "render/animation.hpp"
#include "render/camera.hpp"
#include "signal/conditioning.hpp"

#include <optional>
#include <string>
#include <vector>

namespace rosemotion::app {

struct RenderArgs {
    std::string input;
    std::optional<int> frame;  ///< 1-based
    std::optional<double> time_s;
    std::string frames;  ///< "A:B[:STEP]" (1-based, inclusive)
    std::string sheet;   ///< "CxR"
    std::string out;
    std::string size;  ///< "WxH"
    std::string view = "front";
    std::string camera;  ///< "AZ,EL[,DIST]"
    bool ortho = false;
    std::string reference;  ///< first-frame | anybody-horizontal | anybody-vertical
    std::string ghost;      ///< "reference" or a file
    std::string trail;      ///< joint name
    double trail_window_s = 1.0;
    bool labels = false, no_grid = false, no_axes = false, caption = false, quiet = false;
    bool no_antialias = false;
    int png_level = 2;
    /// --resample / --filter / --max-gap: the recording or take is
    /// conditioned before it is drawn (docs/signals.md 5); not for a BVH or an edit.
    std::optional<SignalOptions> signals;
};

/// Validates the arguments, loads the input and writes the picture(s).
/// Returns the exit code (2 for bad usage, with the message on stderr);
/// throws InputError for bad input files and std::runtime_error for a
/// missing OSMesa and other failures.
int run_render(const RenderArgs& args);

/// For `rosemotion bench render`: renders `frames` (0-based) of a file to
/// numbered PNGs in `dir`, and returns the wall time of the render loop
/// (context and renderer set-up excluded) in seconds. With `png` false
/// nothing is encoded or written (render and read-back only).
struct BatchTiming {
    double seconds = 0;
    int images = 0;
    std::string gl;
};
BatchTiming time_batch_render(const std::string& input, int width, int height, const std::string& dir, bool png,
                              int png_level, int max_frames);

}  // namespace rosemotion::app
