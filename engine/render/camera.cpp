#include "render/camera.hpp"

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_projection.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>

namespace rosemotion::render {

std::optional<ViewPreset> parse_view_preset(const std::string& s) {
    if (s == "front") return ViewPreset::Front;
    if (s == "side") return ViewPreset::Side;
    if (s == "top") return ViewPreset::Top;
    if (s == "sensor") return ViewPreset::Sensor;
    return std::nullopt;
}

const char* to_string(ViewPreset v) {
    switch (v) {
        case ViewPreset::Front:
            return "front";
        case ViewPreset::Side:
            return "side";
        case ViewPreset::Top:
            return "top";
        case ViewPreset::Sensor:
            return "sensor";
    }
    return "?";
}

void Camera::axes(Vec3& right, Vec3& up, Vec3& back) const {
    double az = azimuth_deg * kDegToRad, el = elevation_deg * kDegToRad;
    back = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    right = {std::cos(az), 0, -std::sin(az)};
    up = cross(back, right);
}

Vec3 Camera::eye() const {
    Vec3 r, u, b;
    axes(r, u, b);
    return target + b * distance;
}

DMat4 Camera::view() const {
    Vec3 r, u, b;
    axes(r, u, b);
    return glm::lookAt(to_glm(target + b * distance), to_glm(target), to_glm(u));
}

DMat4 Camera::projection(double aspect, double scene_radius) const {
    double r = std::max(scene_radius, 1e-6);
    double t = std::tan(0.5 * fov_y_deg * kDegToRad);
    if (orthographic) {
        double h = distance * t, w = h * aspect;
        return glm::ortho(-w, w, -h, h, distance - 8 * r, distance + 8 * r);
    }
    double n = std::max(distance - 4 * r, distance * 0.02), f = distance + 8 * r;
    return glm::perspective(fov_y_deg * kDegToRad, aspect, n, f);
}

DMat4 Camera::view_projection(double aspect, double scene_radius) const {
    return projection(aspect, scene_radius) * view();
}

void Camera::orbit(double d_az, double d_el) {
    azimuth_deg = std::fmod(azimuth_deg + d_az, 360.0);
    elevation_deg = std::clamp(elevation_deg + d_el, -90.0, 90.0);
}

void Camera::pan(double dx_px, double dy_px, const Viewport& vp) {
    Vec3 r, u, b;
    axes(r, u, b);
    double world_per_px = 2 * distance * std::tan(0.5 * fov_y_deg * kDegToRad) / std::max(vp.height, 1);
    target = target - r * (dx_px * world_per_px) + u * (dy_px * world_per_px);
}

void Camera::zoom(double factor) { distance = std::max(distance * factor, 1e-3); }

void apply_preset(Camera& c, ViewPreset p) {
    switch (p) {
        case ViewPreset::Front:
            c.azimuth_deg = 0;
            c.elevation_deg = 20;
            break;
        case ViewPreset::Side:
            c.azimuth_deg = 90;
            c.elevation_deg = 15;
            break;
        case ViewPreset::Top:
            c.azimuth_deg = 0;
            c.elevation_deg = 90;
            break;
        case ViewPreset::Sensor:
            c.azimuth_deg = 180;
            c.elevation_deg = -90;
            break;
    }
}

void frame_points(Camera& c, const std::vector<Vec3>& pts, double aspect, double margin) {
    if (pts.empty()) return;
    Vec3 r, u, b;
    c.axes(r, u, b);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (Vec3 p : pts) {
        double v[3] = {dot(p, r), dot(p, u), dot(p, b)};
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], v[k]);
            hi[k] = std::max(hi[k], v[k]);
        }
    }
    double mid[3];
    for (int k = 0; k < 3; ++k) mid[k] = 0.5 * (lo[k] + hi[k]);
    c.target = r * mid[0] + u * mid[1] + b * mid[2];
    double ty = std::tan(0.5 * c.fov_y_deg * kDegToRad) * (1 - margin), tx = ty * aspect;
    double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-6});
    if (c.orthographic) {
        double h = std::max({0.5 * (hi[1] - lo[1]), 0.5 * (hi[0] - lo[0]) / aspect, 1e-6 * extent});
        c.distance = h / ty;
        return;
    }
    double d = 0;
    for (Vec3 p : pts) {
        Vec3 q = p - c.target;
        double x = std::fabs(dot(q, r)), y = std::fabs(dot(q, u)), z = dot(q, b);
        d = std::max({d, z + x / tx, z + y / ty});
    }
    c.distance = std::max(d, 0.5 * extent + 1e-6);
}

Ray pixel_ray(const Camera& c, const Viewport& vp, double scene_radius, double px, double py) {
    // Window coordinates: GL's lower-left origin, depth 0 (near) .. 1 (far).
    const glm::dvec4 window{0, 0, vp.width, vp.height};
    const double wy = vp.height - py;
    const DMat4 proj = c.projection(vp.aspect(), scene_radius), view = c.view();
    const glm::dvec3 a = glm::unProject(glm::dvec3(px, wy, 0), view, proj, window);
    const glm::dvec3 b = glm::unProject(glm::dvec3(px, wy, 1), view, proj, window);
    return {from_glm(a), normalized(from_glm(b - a))};
}

std::optional<Projected> project(const Camera& c, const Viewport& vp, double scene_radius, Vec3 p) {
    const glm::dvec4 h = c.view_projection(vp.aspect(), scene_radius) * glm::dvec4(to_glm(p), 1.0);
    if (h.w <= 1e-12) return std::nullopt;  // behind the eye (glm::project would mirror it)
    Projected out;
    out.px = (h.x / h.w * 0.5 + 0.5) * vp.width;
    out.py = (0.5 - h.y / h.w * 0.5) * vp.height;
    Vec3 r, u, b;
    c.axes(r, u, b);
    out.depth = dot(c.eye() - p, b);
    return out;
}

double nice_grid_spacing(double size) {
    double target = std::max(size, 1e-9) / 4;
    double p = std::pow(10.0, std::floor(std::log10(target)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * p <= target) return m * p;
    return p;
}

}  // namespace rosemotion::render
