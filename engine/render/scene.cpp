#include "render/scene.hpp"

#include <algorithm>
#include <cmath>

namespace rosemotion::render {

Rgb part_color(PartColor p) {
    auto c = [](int r, int g, int b) { return Rgb{r / 255.0f, g / 255.0f, b / 255.0f}; };
    switch (p) {
        case PartColor::Thumb:
            return c(225, 87, 89);
        case PartColor::Index:
            return c(242, 142, 43);
        case PartColor::Middle:
            return c(89, 161, 79);
        case PartColor::Ring:
            return c(78, 121, 167);
        case PartColor::Pinky:
            return c(176, 122, 161);
        case PartColor::Palm:
            return c(150, 150, 150);
        case PartColor::Left:
            return c(78, 121, 167);
        case PartColor::Right:
            return c(225, 87, 89);
        case PartColor::Centre:
            return c(140, 140, 140);
    }
    return c(128, 128, 128);
}

Rgb joint_color(PartColor p) {
    Rgb c = part_color(p);
    const float k = 0.2f;
    return {c.r + (1 - c.r) * k, c.g + (1 - c.g) * k, c.b + (1 - c.b) * k};
}

std::vector<Vec3> Scene::framing_points() const {
    std::vector<Vec3> pts;
    for (const auto* list : {&figures, &ghosts})
        for (const Figure& f : *list)
            for (const FigureJoint& j : f.joints)
                if (j.visible && j.frame)
                    for (int k = 0; k < 3; ++k)  // the sphere's bounding box, not only its centre
                        for (double sign : {-1.0, 1.0}) {
                            Vec3 p = j.position;
                            p[k] += sign * j.radius;
                            pts.push_back(p);
                        }
    for (const Trail& t : trails) pts.insert(pts.end(), t.points.begin(), t.points.end());
    return pts;
}

double Scene::radius() const {
    std::vector<Vec3> pts = framing_points();
    if (pts.empty()) return 100;
    Vec3 lo = pts[0], hi = pts[0];
    for (Vec3 p : pts)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    return std::max(0.5 * norm(hi - lo), 1e-3);
}

JointRef pick_joint(const Scene& scene, const Camera& camera, const Viewport& vp, double px, double py,
                    double tolerance_px) {
    double radius = scene.radius();
    Ray ray = pixel_ray(camera, vp, radius, px, py);
    double world_per_px_at_1 = 2 * std::tan(0.5 * camera.fov_y_deg * kDegToRad) / vp.height;
    JointRef best;
    double best_t = 1e300;
    for (int fi = 0; fi < static_cast<int>(scene.figures.size()); ++fi) {
        const Figure& f = scene.figures[static_cast<std::size_t>(fi)];
        for (int ji = 0; ji < static_cast<int>(f.joints.size()); ++ji) {
            const FigureJoint& j = f.joints[static_cast<std::size_t>(ji)];
            if (!j.visible) continue;
            Vec3 oc = j.position - ray.origin;
            double along = dot(oc, ray.direction);
            if (along <= 0) continue;
            double depth = camera.orthographic ? camera.distance : along;
            double r = std::max(j.radius, tolerance_px * world_per_px_at_1 * depth);
            double d2 = dot(oc, oc) - along * along;
            if (d2 > r * r) continue;
            double t = along - std::sqrt(std::max(r * r - d2, 0.0));
            if (t < best_t) {
                best_t = t;
                best = {fi, ji};
            }
        }
    }
    return best;
}

}  // namespace rosemotion::render
