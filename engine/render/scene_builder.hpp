// Scene building shared by `rosemotion render` and the editor's viewport:
// what to draw for a frame of an Animation (figures, a ghost, a joint
// trail, grid/axes/labels), how to aim the camera at a set of frames, which
// frames a series or contact sheet shows, and the contact sheet's layout.
// GL-free except draw_view and draw_contact_sheet, which draw with a
// Renderer into the bound framebuffer.
//
// Units: positions in scene units (mm for Leap takes and hand BVHs; see
// Animation::unit()), times in seconds from the first frame, frames 0-based,
// pixels with the origin where each function says.
#pragma once

#include "render/animation.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rosemotion::render {

/// The second, translucent pose drawn with the figures.
enum class GhostSource {
    None,
    Reference,  ///< the pose the angles are measured from (Animation::reference_figures)
    Animation,  ///< another file's figures at the same time (SceneInputs::ghost)
};

/// How a frame is shown. Defaults are the command line's defaults.
struct ViewOptions {
    ViewPreset view = ViewPreset::Front;  ///< camera angles unless `orbit` is set
    struct Orbit {
        double azimuth_deg = 0, elevation_deg = 0;  ///< as Camera's (elevation -90..90)
    };
    std::optional<Orbit> orbit;      ///< overrides the preset's angles
    std::optional<double> distance;  ///< fixed eye distance (scene units); else framing picks it
    bool orthographic = false;

    GhostSource ghost = GhostSource::None;
    std::optional<ReferenceMode> reference;  ///< for GhostSource::Reference; nullopt: first frame (takes)

    std::string trail_joint;      ///< full joint name (case-insensitive); empty: no trail
    double trail_window_s = 1.0;  ///< seconds of trail before the frame (>= 0)
    /// The trail's earliest animation frame (the editor: the first frame of
    /// the clip segment shown, so the trail does not cross a cut); 0: none.
    int trail_first_frame = 0;

    bool labels = false;   ///< joint labels
    bool grid = true;      ///< floor grid
    bool axes = true;      ///< orientation gizmo
    bool caption = false;  ///< "frame N · T s" in the top-left corner (draw_view)
};

/// What is drawn: the main animation and, for GhostSource::Animation, the
/// ghost's. Animations share their data, so copies are cheap.
struct SceneInputs {
    Animation main;
    std::optional<Animation> ghost;
};

/// The camera the options ask for before framing: preset or orbit angles,
/// projection, and the fixed distance if any.
Camera view_camera(const ViewOptions& options);

/// A camera aimed at content, and the floor grid spacing for its size.
struct Framing {
    Camera camera;
    double grid_spacing = 10;  ///< scene units, a "nice" 1/2/5 x 10^k step
};

/// Aims `camera` (keeping its angles and projection) so that the scenes of
/// all `frames` fit a viewport of `aspect`; the distance is kept when the
/// options fix it. At most ~400 of the frames are sampled (evenly). With
/// nothing to frame (no hands in those frames) the camera looks at the
/// usual hand height (y = 200 mm, distance 600) or the origin (500).
Framing frame_view(const SceneInputs& inputs, const ViewOptions& options, const Camera& camera,
                   std::span<const int> frames, double aspect);

/// The scene of one frame (0-based; out of range throws std::out_of_range).
/// Grid spacing is left at its default: take it from a Framing.
Scene build_scene(const SceneInputs& inputs, const ViewOptions& options, int frame);
/// The scene of the frame nearest to `t_s` seconds (Animation::nearest_frame).
Scene build_scene_at(const SceneInputs& inputs, const ViewOptions& options, double t_s);

/// "frame 12 · 0.193 s" (1-based frame number).
std::string frame_caption(const Animation& animation, int frame);

/// Frames first..last (0-based, inclusive) every `step` (>= 1).
std::vector<int> series_frames(int first, int last, int step);
/// min(count, last - first + 1) frames spread evenly over first..last
/// (0-based, inclusive; both ends included when count >= 2), rounded.
std::vector<int> evenly_spaced_frames(int first, int last, int count);

/// A contact sheet: a header line, then rows of cells with a caption under
/// each. Pixel rectangles are measured from the sheet's TOP-left corner.
struct SheetLayout {
    int cell_width = 0, cell_height = 0, columns = 1, rows = 1;
    int gap = 4;                ///< between cells and around them
    double caption_px = 11;     ///< caption text size
    int caption_height = 0;     ///< band under each cell
    double header_px = 12;      ///< header text size
    int header_height = 0;      ///< band at the top
    int width = 0, height = 0;  ///< the whole sheet
    /// Cell i's viewport in GL convention (lower-left origin) within the sheet.
    Viewport cell(int i) const;
    /// Top edge of cell i, pixels from the sheet's top.
    int cell_top(int i) const;
    int cell_left(int i) const;
};
/// Layout of `cells` cells of cell_width x cell_height in `columns` columns.
SheetLayout contact_sheet_layout(int cells, int columns, int cell_width, int cell_height);

/// Draws the frame's scene (framed by `framing`) into `viewport` of the
/// bound framebuffer, and the caption when the options ask for it.
/// `show_scale`: the "grid 20 mm" text in the corner.
void draw_view(Renderer& renderer, const SceneInputs& inputs, const ViewOptions& options, const Framing& framing,
               int frame, const Viewport& viewport, bool show_scale = true);

/// Draws a whole contact sheet into the bound framebuffer of layout.width x
/// layout.height: white paper, `header` at the top, then one cell per frame
/// with its caption. The grid scale is not drawn per cell (say it in the header).
void draw_contact_sheet(Renderer& renderer, const SceneInputs& inputs, const ViewOptions& options,
                        const Framing& framing, const SheetLayout& layout, std::span<const int> frames,
                        const std::string& header);

}  // namespace rosemotion::render
