// The viewer's camera: an orbit camera (target, azimuth, elevation,
// distance) with presets, framing and pixel <-> ray mapping. GL-free; the
// matrices are GLM's, computed in double: the shaders get them rounded to
// float, tests and picking use them as they are.
//
// World frame: the scene's own (Leap: right-handed, millimetres, +y up, +z
// toward the user; docs/skeleton.md 2). Azimuth turns about +y, 0 deg puts the
// eye on the +z side (the user's side of the sensor), 90 deg on +x.
// Elevation is the eye's angle above the horizontal plane (-90..90).
#pragma once

#include "model/math.hpp"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <vector>

namespace rosemotion::render {

/// 4x4 matrices and vectors are GLM's (Debian libglm-dev): column-major,
/// m[col][row], clip space z in -1..1 as OpenGL has it. The camera computes
/// in double (DMat4); shaders get floats: Mat4(m) and glm::value_ptr.
/// Products, glm::inverse, glm::project and glm::unProject apply to both.
using Mat4 = glm::mat4;
using DMat4 = glm::dmat4;

/// The engine's vector as GLM's and back (same frame, same units).
inline glm::dvec3 to_glm(Vec3 v) { return {v.x, v.y, v.z}; }
inline Vec3 from_glm(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

/// A pixel rectangle, GL convention: (x, y) is the lower-left corner.
struct Viewport {
    int x = 0, y = 0, width = 1, height = 1;
    double aspect() const { return static_cast<double>(width) / height; }
};

enum class ViewPreset { Front, Side, Top, Sensor };
std::optional<ViewPreset> parse_view_preset(const std::string& s);
const char* to_string(ViewPreset v);

struct Camera {
    Vec3 target;  ///< orbit centre, scene units
    double azimuth_deg = 0;
    double elevation_deg = 15;
    double distance = 500;      ///< eye to target, scene units
    double fov_y_deg = 30;      ///< vertical field of view (perspective)
    bool orthographic = false;  ///< then the view height is 2*distance*tan(fov/2)

    /// Eye position and the orthonormal camera axes (right, up, back = -forward).
    Vec3 eye() const;
    void axes(Vec3& right, Vec3& up, Vec3& back) const;

    /// World -> eye space (eye at the origin looking down -z, +y up): a
    /// glm::lookAt from eye() to `target` with the camera's up axis.
    DMat4 view() const;
    /// Eye -> clip space: glm::perspective (fov_y_deg, aspect) or, when
    /// orthographic, glm::ortho of the view height. Near and far planes come
    /// from the distance and the scene radius (scene units).
    DMat4 projection(double aspect, double scene_radius) const;
    /// projection(aspect, scene_radius) * view().
    DMat4 view_projection(double aspect, double scene_radius) const;

    /// Editor controls. Orbit in degrees; pan by a pixel delta of a
    /// viewport; zoom multiplies the distance (factor < 1 moves closer).
    void orbit(double d_azimuth_deg, double d_elevation_deg);
    void pan(double dx_px, double dy_px, const Viewport& viewport);
    void zoom(double factor);
};

/// The preset's angles: front (0, 20), side (90, 15), top (0, 90), sensor
/// (180, -90: from below, where the Leap sensor looks up at the palm, with
/// the fingers pointing up in the picture).
void apply_preset(Camera& camera, ViewPreset preset);

/// Sets target and distance so that every point fits in a viewport of this
/// aspect with `margin` (fraction of the half-size left free) around it,
/// keeping the camera's angles. Points empty: leaves the camera unchanged.
void frame_points(Camera& camera, const std::vector<Vec3>& points, double aspect, double margin = 0.08);

/// World-space ray through a pixel centre (px, py measured from the
/// viewport's TOP-left corner, in pixels).
struct Ray {
    Vec3 origin, direction;  ///< direction is unit length
};
Ray pixel_ray(const Camera& camera, const Viewport& viewport, double scene_radius, double px, double py);

/// Where a world point lands: pixel coordinates from the viewport's top-left
/// corner and the view depth; nullopt behind the eye.
struct Projected {
    double px = 0, py = 0, depth = 0;
};
std::optional<Projected> project(const Camera& camera, const Viewport& viewport, double scene_radius, Vec3 p);

/// A "nice" grid spacing (1, 2 or 5 times a power of ten) near size / 4.
double nice_grid_spacing(double size);

}  // namespace rosemotion::render
