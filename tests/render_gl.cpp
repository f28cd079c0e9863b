// The renderer against a real GL (OSMesa): shader build errors carry the full
// log, the shader interface check, GL state saved and restored around every
// draw (what Dear ImGui shares), drawing into a sub-viewport, the loader.
#include "render_support.hpp"

#include "formats/leap/leap_recording.hpp"
#include "render/animation.hpp"
#include "render/shader.hpp"
#include "test_util.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>

using namespace rosemotion;
using namespace rosemotion::render;

namespace {

Scene pinch_scene(int frame, Camera& cam, double aspect) {
    static Animation anim =
        Animation::from_take(read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json.lz")));
    Scene s;
    s.figures = anim.figures(frame);
    s.ghosts = anim.reference_figures(frame, std::nullopt);
    Trail t;
    for (int f = std::max(0, frame - 20); f <= frame; ++f) {
        t.points.push_back(*anim.joint_position(f, "RightHandIndex4_Nub"));
        t.ages.push_back((frame - f) / 20.0);
    }
    t.part = PartColor::Index;
    t.radius = 2;
    s.trails.push_back(t);
    s.show_labels = true;
    s.floor_y = anim.floor_y();
    s.grid_spacing = 20;
    apply_preset(cam, ViewPreset::Front);
    frame_points(cam, s.framing_points(), aspect);
    return s;
}

}  // namespace

TEST_CASE("render gl: a shader that does not compile reports its file and the full compiler log") {
    rendertest::Headless h(64, 64);
    ShaderSource vs = embedded_shader("impostor.vert");
    ShaderSource bad{"broken.frag",
                     "#version 330 core\nout vec4 o;\nvoid main() {\n    o = vec4(undeclared_thing, 1.0);\n}\n"};
    try {
        ShaderProgram p(h.renderer->gl(), vs, bad, false);
        FAIL("a broken shader compiled");
    } catch (const ShaderError& e) {
        std::string what = e.what();
        CAPTURE(what);
        CHECK(e.stage() == "fragment");
        CHECK(e.files() == "broken.frag");
        CHECK(what.find("broken.frag") != std::string::npos);
        CHECK(what.find("undeclared_thing") != std::string::npos);  // Mesa names the identifier
        CHECK(what.find("0:4(") != std::string::npos);              // ... and where: source 0, line 4
        CHECK(what.find(e.log()) != std::string::npos);             // the whole log is in the message
        CHECK(!e.log().empty());
    }
}

TEST_CASE("render gl: a program that does not link reports the link log") {
    rendertest::Headless h(64, 64);
    ShaderSource vs{
        "a.vert",
        "#version 330 core\nout vec3 v_value;\nvoid main() { v_value = vec3(1.0); gl_Position = vec4(0.0); }\n"};
    ShaderSource fs{"b.frag", "#version 330 core\nin vec4 v_value;\nout vec4 o;\nvoid main() { o = v_value; }\n"};
    try {
        ShaderProgram p(h.renderer->gl(), vs, fs, false);
        FAIL("mismatched stages linked");
    } catch (const ShaderError& e) {
        CAPTURE(std::string(e.what()));
        CHECK(e.stage() == "link");
        CHECK(std::string(e.what()).find("a.vert + b.frag") != std::string::npos);
        CHECK(std::string(e.what()).find("v_value") != std::string::npos);
    }
}

TEST_CASE("render gl: every shader file compiles and links, and the renderer sets exactly the uniforms they have") {
    rendertest::Headless h(320, 240, /*checking=*/true);
    Camera cam;
    Scene s = pinch_scene(60, cam, 320.0 / 240);
    h.renderer->draw(s, cam, h.target->viewport());
    h.renderer->draw_text("text 1.0 s", 5, 5, 12, {0, 0, 0}, TextAlign::Left, h.target->viewport());
    auto problems = h.renderer->interface_problems();
    for (auto& p : problems) MESSAGE(p);
    CHECK(problems.empty());

    // The check itself: a misspelt or wrongly typed uniform, and one never set.
    ShaderProgram p(h.renderer->gl(), embedded_shader("grid.vert"), embedded_shader("grid.frag"), true);
    p.use();
    p.set("u_spacin", 1.0f);
    p.set("u_spacing", 1, 2);
    p.check_ready();
    auto& pr = p.problems();
    auto has = [&](const std::string& want) {
        for (auto& x : pr)
            if (x.find(want) != std::string::npos) return true;
        return false;
    };
    CHECK(has("u_spacin is not an active uniform"));
    CHECK(has("u_spacing is set with the wrong type"));
    CHECK(has("active uniform u_extent was never set"));
    CHECK(p.active_uniforms().count("u_view_proj") == 1);
}

TEST_CASE("render gl: draw restores the GL state it shares with Dear ImGui") {
    rendertest::Headless h(200, 150);
    const GlApi& gl = h.renderer->gl();
    // A state as ImGui's OpenGL3 backend might leave it.
    ShaderProgram other(gl, embedded_shader("text.vert"), embedded_shader("text.frag"), false);
    GLuint vao = 0, vbo = 0, tex = 0;
    gl.GenVertexArrays(1, &vao);
    gl.GenBuffers(1, &vbo);
    gl.GenTextures(1, &tex);
    gl.UseProgram(other.id());
    gl.BindVertexArray(vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.ActiveTexture(GL_TEXTURE3);
    gl.BindTexture(GL_TEXTURE_2D, tex);
    gl.Enable(GL_BLEND);
    gl.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.Disable(GL_DEPTH_TEST);
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(3, 4, 50, 60);
    gl.Viewport(1, 2, 30, 40);
    gl.Enable(GL_CULL_FACE);
    gl.DepthMask(GL_FALSE);
    gl.ClearColor(0.1f, 0.2f, 0.3f, 0.4f);

    Camera cam;
    Scene s = pinch_scene(40, cam, 200.0 / 150);
    h.renderer->draw(s, cam, {10, 10, 150, 120});
    h.renderer->draw_text("x", 1, 1, 10, {0, 0, 0}, TextAlign::Left, {0, 0, 200, 150}, true);
    h.renderer->fill({0, 0, 5, 5}, {1, 0, 0});

    GLint i = 0, v4[4] = {0, 0, 0, 0};
    gl.GetIntegerv(GL_CURRENT_PROGRAM, &i);
    CHECK(i == static_cast<GLint>(other.id()));
    gl.GetIntegerv(GL_VERTEX_ARRAY_BINDING, &i);
    CHECK(i == static_cast<GLint>(vao));
    gl.GetIntegerv(GL_ARRAY_BUFFER_BINDING, &i);
    CHECK(i == static_cast<GLint>(vbo));
    gl.GetIntegerv(GL_ACTIVE_TEXTURE, &i);
    CHECK(i == GL_TEXTURE3);
    gl.GetIntegerv(GL_TEXTURE_BINDING_2D, &i);
    CHECK(i == static_cast<GLint>(tex));
    CHECK(gl.IsEnabled(GL_BLEND));
    CHECK(!gl.IsEnabled(GL_DEPTH_TEST));
    CHECK(gl.IsEnabled(GL_SCISSOR_TEST));
    CHECK(gl.IsEnabled(GL_CULL_FACE));
    gl.GetIntegerv(GL_SCISSOR_BOX, v4);
    CHECK((v4[0] == 3 && v4[1] == 4 && v4[2] == 50 && v4[3] == 60));
    gl.GetIntegerv(GL_VIEWPORT, v4);
    CHECK((v4[0] == 1 && v4[1] == 2 && v4[2] == 30 && v4[3] == 40));
    gl.GetIntegerv(GL_BLEND_SRC_RGB, &i);
    CHECK(i == GL_SRC_ALPHA);
    gl.GetIntegerv(GL_BLEND_DST_ALPHA, &i);
    CHECK(i == GL_ONE_MINUS_SRC_ALPHA);
    GLboolean mask = GL_TRUE;
    gl.GetBooleanv(GL_DEPTH_WRITEMASK, &mask);
    CHECK(mask == GL_FALSE);
    GLfloat cc[4];
    gl.GetFloatv(GL_COLOR_CLEAR_VALUE, cc);
    CHECK(cc[2] == doctest::Approx(0.3f));
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &i);
    CHECK(i != 0);  // still the offscreen target
    CHECK(gl.GetError() == GL_NO_ERROR);
    gl.DeleteTextures(1, &tex);
    gl.DeleteBuffers(1, &vbo);
    gl.DeleteVertexArrays(1, &vao);
}

TEST_CASE("render gl: a scene drawn into a sub-viewport leaves the rest of the framebuffer alone") {
    rendertest::Headless h(120, 90);
    h.renderer->fill({0, 0, 120, 90}, {1, 0, 1});
    Camera cam;
    Scene s = pinch_scene(10, cam, 60.0 / 40);
    h.renderer->draw(s, cam, {20, 30, 60, 40});  // GL: lower-left corner at (20, 30)
    Image img = h.grab();
    int outside_magenta = 0, inside_magenta = 0, outside = 0, inside = 0;
    for (int y = 0; y < 90; ++y)
        for (int x = 0; x < 120; ++x) {
            const auto* p = img.pixel(x, y);
            bool magenta = p[0] == 255 && p[1] == 0 && p[2] == 255;
            int gl_y = 89 - y;
            bool in = x >= 20 && x < 80 && gl_y >= 30 && gl_y < 70;
            (in ? inside : outside)++;
            (in ? inside_magenta : outside_magenta) += magenta;
        }
    CHECK(outside_magenta == outside);
    CHECK(inside_magenta == 0);
}

TEST_CASE("render gl: the loader table names what a context lacks") {
    rendertest::Headless h(8, 8);  // keeps an OSMesa context current
    static GlProcLoader real = nullptr;
    real = h.context.proc_loader();
    GlApi api;
    CHECK_NOTHROW(api.load(real));
    GlProcLoader without_blit = [](const char* n) -> void* {
        return std::strcmp(n, "glBindSampler") == 0 || std::strcmp(n, "glDrawArraysInstanced") == 0 ? nullptr : real(n);
    };
    try {
        GlApi a2;
        a2.load(without_blit);
        FAIL("loaded without two functions");
    } catch (const std::runtime_error& e) {
        std::string w = e.what();
        CHECK(w.find("glBindSampler") != std::string::npos);
        CHECK(w.find("glDrawArraysInstanced") != std::string::npos);
    }
    CHECK(h.context.description().find("OpenGL") != std::string::npos);
}
