// What the renderer draws, as plain data (GL-free): figures (joints as
// spheres, bones as tapered capsules), ghost figures, joint trails, the floor
// grid and the overlays. Positions are in scene units (mm for Leap data).
#pragma once

#include "render/camera.hpp"

#include <string>
#include <vector>

namespace rosemotion::render {

struct Rgb {
    float r = 0, g = 0, b = 0;
};

/// The colours the renderer uses for skeleton parts (Tableau 10 hues, in
/// finger order: red, orange, green, blue, purple; well apart in hue, so
/// tests can tell fingers apart in a picture).
enum class PartColor : std::uint8_t { Thumb = 0, Index, Middle, Ring, Pinky, Palm, Left, Right, Centre };
Rgb part_color(PartColor part);
/// The colour joints of a part get (the part's colour lightened).
Rgb joint_color(PartColor part);

struct FigureJoint {
    Vec3 position;
    double radius = 1;
    PartColor part = PartColor::Centre;
    std::string name;   ///< full name (picking, trails)
    std::string label;  ///< short text drawn when labels are on
    bool frame = true;  ///< counts for framing the camera
    bool visible = true;
};

struct FigureBone {
    int a = 0, b = 0;  ///< joint indices
    double radius_a = 1, radius_b = 1;
    PartColor part = PartColor::Centre;
};

struct Figure {
    std::vector<FigureJoint> joints;
    std::vector<FigureBone> bones;
};

/// A joint's path over a time window; age 0 = now, 1 = the window's start.
struct Trail {
    std::vector<Vec3> points;
    std::vector<double> ages;
    double radius = 1;
    PartColor part = PartColor::Centre;
};

struct Scene {
    std::vector<Figure> figures;
    std::vector<Figure> ghosts;  ///< drawn translucent, in one colour
    std::vector<Trail> trails;
    bool show_grid = true;
    bool show_axes = true;  ///< the orientation gizmo in the lower-left corner
    bool show_labels = false;
    bool show_scale = true;    ///< "grid 20 mm" in the lower-right corner
    double floor_y = 0;        ///< height of the floor grid
    double grid_spacing = 10;  ///< minor line spacing; major lines every 5
    std::string unit = "mm";   ///< for the scale text ("" when unknown)

    /// Points the camera frames: the bounding boxes of the visible joints
    /// flagged `frame` of figures and ghosts, and the trails.
    std::vector<Vec3> framing_points() const;
    /// Radius of the framed content around its centre (near/far planes).
    double radius() const;
};

/// Which joint is under a pixel (px, py from the viewport's top-left): the
/// nearest joint sphere the pixel's ray hits, its radius widened to at least
/// `tolerance_px` pixels. figure -1 when none.
struct JointRef {
    int figure = -1, joint = -1;
};
JointRef pick_joint(const Scene& scene, const Camera& camera, const Viewport& viewport, double px, double py,
                    double tolerance_px = 4);

}  // namespace rosemotion::render
