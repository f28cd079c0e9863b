// The picture agrees with the geometry: every joint of a known frame
// projects (with the camera's own matrices) onto pixels of its finger's
// colour, and picking that pixel names that joint.
#include "render_support.hpp"

#include "formats/leap/leap_recording.hpp"
#include "render/animation.hpp"
#include "test_util.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace rosemotion;
using namespace rosemotion::render;

namespace {

struct Hsv {
    double h = 0, s = 0, v = 0;  // degrees, 0..1, 0..1
};
Hsv to_hsv(double r, double g, double b) {
    double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
    Hsv o;
    o.v = mx;
    o.s = mx > 0 ? d / mx : 0;
    if (d <= 0) return o;
    if (mx == r)
        o.h = 60 * std::fmod((g - b) / d + 6, 6.0);
    else if (mx == g)
        o.h = 60 * ((b - r) / d + 2);
    else
        o.h = 60 * ((r - g) / d + 4);
    return o;
}
double hue_distance(double a, double b) {
    double d = std::fabs(a - b);
    return std::min(d, 360 - d);
}

// The part whose colour a pixel shows: the finger with the nearest hue, or
// Palm for a grey pixel; Centre for anything else (background).
PartColor classify(const std::uint8_t* p) {
    Hsv c = to_hsv(p[0] / 255.0, p[1] / 255.0, p[2] / 255.0);
    if (c.s < 0.08 && c.v > 0.3 && c.v < 0.85) return PartColor::Palm;
    if (c.s < 0.12) return PartColor::Centre;
    PartColor best = PartColor::Centre;
    double bd = 1e9;
    for (PartColor f : {PartColor::Thumb, PartColor::Index, PartColor::Middle, PartColor::Ring, PartColor::Pinky}) {
        Rgb k = part_color(f);
        double d = hue_distance(c.h, to_hsv(k.r, k.g, k.b).h);
        if (d < bd) bd = d, best = f;
    }
    return bd < 25 ? best : PartColor::Centre;
}

const char* part_name(PartColor p) {
    static const char* n[] = {"thumb", "index", "middle", "ring", "pinky", "palm", "left", "right", "other"};
    return n[static_cast<int>(p)];
}

}  // namespace

TEST_CASE("render projection: every joint of an open hand lands on its finger's colour, and picking finds it") {
    // The first frame of the pinch recording: the hand still open, seen from
    // above and from the sensor below, no joint hides another.
    Animation anim = Animation::from_take(read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json.lz")));
    const int frame = 0;
    for (ViewPreset view : {ViewPreset::Top, ViewPreset::Sensor}) {
        CAPTURE(to_string(view));
        Scene s;
        s.figures = anim.figures(frame);
        REQUIRE(s.figures.size() == 1);
        s.floor_y = anim.floor_y();
        s.grid_spacing = 20;
        const int W = 480, H = 360;
        Camera cam;
        apply_preset(cam, view);
        frame_points(cam, s.framing_points(), static_cast<double>(W) / H);
        rendertest::Headless h(W, H);
        const Viewport vp = h.target->viewport();
        h.renderer->draw(s, cam, vp);
        Image img = h.grab();
        int checked = 0;
        const Figure& f = s.figures[0];
        for (int j = 0; j < static_cast<int>(f.joints.size()); ++j) {
            const FigureJoint& jt = f.joints[static_cast<std::size_t>(j)];
            if (!jt.visible || !jt.frame) continue;
            CAPTURE(jt.name);
            auto p = project(cam, vp, s.radius(), jt.position);
            REQUIRE(p);
            int px = static_cast<int>(std::floor(p->px)), py = static_cast<int>(std::floor(p->py));
            REQUIRE(px >= 0);
            REQUIRE(px < W);
            REQUIRE(py >= 0);
            REQUIRE(py < H);
            const std::uint8_t* c = img.pixel(px, py);
            CAPTURE(int(c[0]));
            CAPTURE(int(c[1]));
            CAPTURE(int(c[2]));
            CHECK(std::string(part_name(classify(c))) == part_name(jt.part));
            JointRef picked = pick_joint(s, cam, vp, p->px, p->py);
            CHECK(picked.figure == 0);
            CHECK(picked.joint == j);
            ++checked;
        }
        CHECK(checked == 24);  // 4 thumb + 4 x 5 finger nodes (no arm data: no wrist sphere)
        // A background pixel picks nothing and classifies as background.
        CHECK(pick_joint(s, cam, vp, 2, H / 2).figure == -1);
        CHECK(classify(img.pixel(W - 3, 3)) == PartColor::Centre);
    }
}
