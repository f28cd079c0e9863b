// Body-side colouring of generic BVH skeletons (issue 13 item 8): the side
// comes from the joint name in every common naming style.
#include "test_util.hpp"

#include "formats/bvh/bvh_reader.hpp"
#include "render/animation.hpp"

#include <doctest/doctest.h>

#include <cctype>
#include <cstdio>
#include <functional>

using namespace rosemotion;
using namespace rosemotion::render;

TEST_CASE("render sides: body_side_of knows Left/Right words, L/R words and camelCase prefixes") {
    for (const char* n : {"LeftUpLeg", "mixamorig:LeftArm", "Bip01_L_Thigh", "Bip01 L Hand", "L_hip", "l_hip", "hip_L",
                          "hip_l", "hip.L", "hip.l", "lShldr", "LHipJoint", "shoulder-L"})
        CHECK_MESSAGE(body_side_of(n) == -1, n);
    for (const char* n : {"RightUpLeg", "Bip01_R_Thigh", "Bip01 R Hand", "R_hip", "r_hip", "hip_R", "hip.r", "rForeArm",
                          "RHipJoint", "R_shoulder_jnt"})
        CHECK_MESSAGE(body_side_of(n) == 1, n);
    for (const char* n : {"Hips", "Spine1", "Bip01", "Bip01 Spine", "Bip01_Pelvis", "head_jnt", "Neck", "LowerBack",
                          "root", "Chest2", "FK_back1_jnt"})
        CHECK_MESSAGE(body_side_of(n) == 0, n);
}

TEST_CASE("render sides: a corpus skeleton renamed to other naming styles is coloured the same") {
    const Motion orig = read_bvh(testutil::data("corpus/bvh/cmu_01_01_mb.bvh")).motion;
    auto parts = [](const Motion& m) {
        std::vector<PartColor> p;
        const std::vector<Figure> figures = Animation::from_motion(m).figures(0);
        for (const FigureJoint& j : figures.at(0).joints) p.push_back(j.part);
        return p;
    };
    const std::vector<PartColor> want = parts(orig);
    int left = 0, right = 0;
    for (PartColor c : want) left += c == PartColor::Left, right += c == PartColor::Right;
    REQUIRE(left > 10);
    REQUIRE(right > 10);
    // "LeftUpLeg" / "LHipJoint" -> the style's form of ("UpLeg" / "HipJoint", side).
    using Style = std::function<std::string(const std::string& rest, bool left)>;
    const std::vector<std::pair<const char*, Style>> styles = {
        {"Bip01_L_*", [](const std::string& r, bool l) { return std::string("Bip01_") + (l ? "L_" : "R_") + r; }},
        {"Bip01 L *", [](const std::string& r, bool l) { return std::string("Bip01 ") + (l ? "L " : "R ") + r; }},
        {"L_*", [](const std::string& r, bool l) { return std::string(l ? "L_" : "R_") + r; }},
        {"l_*", [](const std::string& r, bool l) { return std::string(l ? "l_" : "r_") + r; }},
        {"*_L", [](const std::string& r, bool l) { return r + (l ? "_L" : "_R"); }},
        {"*.L", [](const std::string& r, bool l) { return r + (l ? ".L" : ".R"); }},
    };
    for (const auto& [label, style] : styles) {
        Motion m = orig;
        int renamed = 0;
        for (Joint& j : m.skeleton.joints) {
            if (j.end_site) continue;  // named after their parent
            const std::string& n = j.name;
            if (n.rfind("Left", 0) == 0)
                j.name = style(n.substr(4), true), ++renamed;
            else if (n.rfind("Right", 0) == 0)
                j.name = style(n.substr(5), false), ++renamed;
            else if (n.size() > 1 && (n[0] == 'L' || n[0] == 'R') && std::isupper(static_cast<unsigned char>(n[1])))
                j.name = style(n.substr(1), n[0] == 'L'), ++renamed;
        }
        name_end_sites(m.skeleton);
        const std::vector<PartColor> got = parts(m);
        int same = 0;
        for (std::size_t i = 0; i < want.size(); ++i) same += got[i] == want[i];
        std::printf(
            "side colours, %s names: %d renamed joints, %d of %zu joints coloured as the original "
            "(%d left, %d right)\n",
            label, renamed, same, want.size(), left, right);
        CHECK_MESSAGE(got == want, label);
    }
}
