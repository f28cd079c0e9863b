// Camera maths (GL-free): presets, framing, pixel rays, projection, grid
// spacing, editor controls.
#include "render/camera.hpp"
#include "render/scene.hpp"

#include <doctest/doctest.h>

#include <glm/matrix.hpp>
#include <glm/vec4.hpp>

#include <cmath>

using namespace rosemotion;
using namespace rosemotion::render;

TEST_CASE("render camera: presets look where they say") {
    Camera c;
    c.target = {0, 200, 0};
    c.distance = 400;
    Vec3 r, u, b;
    apply_preset(c, ViewPreset::Top);
    c.axes(r, u, b);
    CHECK(b.y == doctest::Approx(1));   // eye above
    CHECK(u.z == doctest::Approx(-1));  // fingers (-z) point up in the picture
    CHECK(c.eye().y == doctest::Approx(600));
    apply_preset(c, ViewPreset::Sensor);
    c.axes(r, u, b);
    CHECK(b.y == doctest::Approx(-1));  // eye below, looking up like the sensor
    CHECK(u.z == doctest::Approx(-1));
    CHECK(r.x == doctest::Approx(-1));  // seen from below, +x is on the left
    apply_preset(c, ViewPreset::Front);
    c.axes(r, u, b);
    CHECK(b.z > 0.9);  // the user's side
    CHECK(r.x == doctest::Approx(1));
    apply_preset(c, ViewPreset::Side);
    c.axes(r, u, b);
    CHECK(b.x > 0.9);
    CHECK(dot(r, u) == doctest::Approx(0).epsilon(1e-12));
    CHECK(norm(cross(r, u) - b) == doctest::Approx(0).epsilon(1e-12));  // right-handed camera frame
    CHECK(parse_view_preset("side") == ViewPreset::Side);
    CHECK(!parse_view_preset("diagonal"));
}

TEST_CASE("render camera: framing puts every point inside the picture with a margin") {
    std::vector<Vec3> pts = {{-40, 150, -90}, {60, 260, 10}, {0, 180, 40}, {25, 300, -60}, {-70, 210, 0}};
    for (double az : {0.0, 35.0, 90.0, 200.0})
        for (double el : {-90.0, -30.0, 0.0, 20.0, 90.0})
            for (bool ortho : {false, true}) {
                CAPTURE(az);
                CAPTURE(el);
                CAPTURE(ortho);
                Camera c;
                c.azimuth_deg = az;
                c.elevation_deg = el;
                c.orthographic = ortho;
                Viewport vp{0, 0, 640, 360};
                frame_points(c, pts, vp.aspect(), 0.1);
                double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
                for (Vec3 p : pts) {
                    auto q = project(c, vp, 150, p);
                    REQUIRE(q);
                    lo_x = std::min(lo_x, q->px), hi_x = std::max(hi_x, q->px);
                    lo_y = std::min(lo_y, q->py), hi_y = std::max(hi_y, q->py);
                    CHECK(q->depth > 0);
                }
                CHECK(lo_x >= 0.04 * 640);
                CHECK(hi_x <= 0.96 * 640);
                CHECK(lo_y >= 0.04 * 360);
                CHECK(hi_y <= 0.96 * 360);
                // Tight: the content spans most of the picture in one direction.
                CHECK(std::max((hi_x - lo_x) / 640, (hi_y - lo_y) / 360) > 0.7);
            }
}

TEST_CASE("render camera: a pixel's ray passes through what projects onto that pixel") {
    Camera c;
    c.target = {10, 200, -30};
    c.azimuth_deg = 30;
    c.elevation_deg = 25;
    c.distance = 500;
    Viewport vp{0, 0, 800, 600};
    for (Vec3 p : {Vec3{10, 200, -30}, Vec3{80, 150, 20}, Vec3{-60, 260, -90}}) {
        auto q = project(c, vp, 200, p);
        REQUIRE(q);
        Ray r = pixel_ray(c, vp, 200, q->px, q->py);
        Vec3 d = p - r.origin;
        double off = norm(d - r.direction * dot(d, r.direction));
        CHECK(off < 1e-3);
        CHECK(norm(r.direction) == doctest::Approx(1));
    }
    // The target is at the picture's centre.
    auto q = project(c, vp, 200, c.target);
    CHECK(q->px == doctest::Approx(400));
    CHECK(q->py == doctest::Approx(300));
}

TEST_CASE("render camera: orbit, pan and zoom") {
    Camera c;
    c.target = {0, 0, 0};
    c.distance = 100;
    c.orbit(30, 100);
    CHECK(c.elevation_deg == 90);  // clamped
    c.orbit(0, -120);
    CHECK(c.elevation_deg == doctest::Approx(-30));
    c.zoom(0.5);
    CHECK(c.distance == doctest::Approx(50));
    Viewport vp{0, 0, 400, 300};
    auto before = project(c, vp, 50, {0, 0, 0});
    c.pan(40, 0, vp);  // drag 40 px right: the scene follows the cursor
    auto after = project(c, vp, 50, {0, 0, 0});
    CHECK(after->px - before->px == doctest::Approx(40).epsilon(0.01));
    CHECK(after->py == doctest::Approx(before->py).epsilon(0.01));
}

TEST_CASE("render camera: grid spacing is 1, 2 or 5 times a power of ten") {
    CHECK(nice_grid_spacing(100) == 20);
    CHECK(nice_grid_spacing(230) == 50);
    CHECK(nice_grid_spacing(39) == 5);
    CHECK(nice_grid_spacing(4) == 1);
    CHECK(nice_grid_spacing(0.7) == doctest::Approx(0.1));
}

TEST_CASE("render camera: view and projection put the eye at the origin and the target on -z, inside the clip volume") {
    Camera c;
    c.target = {15, 210, -40};
    c.distance = 450;
    for (double el : {-90.0, -20.0, 0.0, 35.0, 90.0})
        for (bool ortho : {false, true}) {
            CAPTURE(el);
            CAPTURE(ortho);
            c.azimuth_deg = 70;
            c.elevation_deg = el;
            c.orthographic = ortho;
            const DMat4 view = c.view();
            const glm::dvec4 eye = view * glm::dvec4(to_glm(c.eye()), 1.0);
            CHECK(glm::length(glm::dvec3(eye)) < 1e-9);
            const glm::dvec4 t = view * glm::dvec4(to_glm(c.target), 1.0);
            CHECK(t.x == doctest::Approx(0).epsilon(1e-9));
            CHECK(t.y == doctest::Approx(0).epsilon(1e-9));
            CHECK(t.z == doctest::Approx(-450));
            // The inverse view is the camera's frame: its columns are the axes and the eye.
            Vec3 r, u, b;
            c.axes(r, u, b);
            const DMat4 world = glm::inverse(view);
            CHECK(norm(from_glm(glm::dvec3(world[0])) - r) < 1e-9);
            CHECK(norm(from_glm(glm::dvec3(world[1])) - u) < 1e-9);
            CHECK(norm(from_glm(glm::dvec3(world[2])) - b) < 1e-9);
            CHECK(norm(from_glm(glm::dvec3(world[3])) - c.eye()) < 1e-9);
            // The target lands in the clip volume's middle; a point 4 scene
            // radii behind it is still inside (far plane at distance + 8 r).
            const DMat4 vp = c.view_projection(1.5, 100);
            const glm::dvec4 ct = vp * glm::dvec4(to_glm(c.target), 1.0);
            CHECK(ct.x / ct.w == doctest::Approx(0).epsilon(1e-9));
            CHECK(ct.y / ct.w == doctest::Approx(0).epsilon(1e-9));
            const glm::dvec4 far = vp * glm::dvec4(to_glm(c.target - b * 400.0), 1.0);
            CHECK(std::fabs(far.z / far.w) < 1);
            CHECK(far.z / far.w > ct.z / ct.w);
        }
}
