#include "editor/theme.hpp"

#include "render/embedded_font.hpp"

#include <algorithm>
#include <cmath>

namespace rosemotion::editor {

namespace {
ImVec4 col(int r, int g, int b, float a = 1.0f) { return ImVec4(r / 255.0f, g / 255.0f, b / 255.0f, a); }
}  // namespace

void apply_theme(ImGuiStyle& s) {
    ImGui::StyleColorsDark(&s);
    s.WindowPadding = ImVec2(12, 10);
    s.FramePadding = ImVec2(8, 5);
    s.CellPadding = ImVec2(6, 4);
    s.ItemSpacing = ImVec2(8, 7);
    s.ItemInnerSpacing = ImVec2(6, 5);
    s.IndentSpacing = 16;
    s.ScrollbarSize = 12;
    s.GrabMinSize = 10;
    s.WindowBorderSize = 0;
    s.ChildBorderSize = 1;
    s.PopupBorderSize = 1;
    s.FrameBorderSize = 0;
    s.TabBorderSize = 0;
    s.WindowRounding = 0;
    s.ChildRounding = 4;
    s.FrameRounding = 4;
    s.PopupRounding = 4;
    s.ScrollbarRounding = 6;
    s.GrabRounding = 3;
    s.TabRounding = 4;
    s.WindowTitleAlign = ImVec2(0.0f, 0.5f);

    ImVec4* c = s.Colors;
    c[ImGuiCol_Text] = col(222, 225, 230);
    c[ImGuiCol_TextDisabled] = col(120, 126, 136);
    c[ImGuiCol_WindowBg] = col(32, 34, 38);
    c[ImGuiCol_ChildBg] = col(38, 40, 45);
    c[ImGuiCol_PopupBg] = col(40, 42, 48, 0.98f);
    c[ImGuiCol_Border] = col(54, 57, 64);
    c[ImGuiCol_BorderShadow] = col(0, 0, 0, 0);
    c[ImGuiCol_FrameBg] = col(48, 51, 58);
    c[ImGuiCol_FrameBgHovered] = col(58, 62, 70);
    c[ImGuiCol_FrameBgActive] = col(66, 70, 80);
    c[ImGuiCol_TitleBg] = col(28, 29, 33);
    c[ImGuiCol_TitleBgActive] = col(28, 29, 33);
    c[ImGuiCol_TitleBgCollapsed] = col(28, 29, 33);
    c[ImGuiCol_MenuBarBg] = col(26, 27, 31);
    c[ImGuiCol_ScrollbarBg] = col(0, 0, 0, 0);
    c[ImGuiCol_ScrollbarGrab] = col(70, 74, 84);
    c[ImGuiCol_ScrollbarGrabHovered] = col(86, 91, 103);
    c[ImGuiCol_ScrollbarGrabActive] = col(100, 106, 120);
    c[ImGuiCol_CheckMark] = col(77, 148, 255);
    c[ImGuiCol_SliderGrab] = col(77, 148, 255);
    c[ImGuiCol_SliderGrabActive] = col(110, 168, 255);
    c[ImGuiCol_Button] = col(52, 55, 63);
    c[ImGuiCol_ButtonHovered] = col(64, 68, 78);
    c[ImGuiCol_ButtonActive] = col(77, 148, 255, 0.55f);
    c[ImGuiCol_Header] = col(58, 62, 70);
    c[ImGuiCol_HeaderHovered] = col(66, 70, 80);
    c[ImGuiCol_HeaderActive] = col(77, 148, 255, 0.45f);
    c[ImGuiCol_Separator] = col(54, 57, 64);
    c[ImGuiCol_SeparatorHovered] = col(77, 148, 255, 0.6f);
    c[ImGuiCol_SeparatorActive] = col(77, 148, 255);
    c[ImGuiCol_ResizeGrip] = col(0, 0, 0, 0);
    c[ImGuiCol_ResizeGripHovered] = col(77, 148, 255, 0.5f);
    c[ImGuiCol_ResizeGripActive] = col(77, 148, 255);
    c[ImGuiCol_Tab] = col(40, 42, 48);
    c[ImGuiCol_TabHovered] = col(66, 70, 80);
    c[ImGuiCol_TabActive] = col(52, 55, 63);
    c[ImGuiCol_TabUnfocused] = col(40, 42, 48);
    c[ImGuiCol_TabUnfocusedActive] = col(48, 51, 58);
    c[ImGuiCol_TableHeaderBg] = col(44, 46, 52);
    c[ImGuiCol_TableBorderStrong] = col(54, 57, 64);
    c[ImGuiCol_TableBorderLight] = col(46, 49, 55);
    c[ImGuiCol_TableRowBg] = col(0, 0, 0, 0);
    c[ImGuiCol_TableRowBgAlt] = col(255, 255, 255, 0.025f);
    c[ImGuiCol_TextSelectedBg] = col(77, 148, 255, 0.35f);
    c[ImGuiCol_NavHighlight] = col(77, 148, 255);
    c[ImGuiCol_ModalWindowDimBg] = col(0, 0, 0, 0.5f);
}

ImFont* load_ui_font(ImGuiIO& io, float size_px) {
    std::size_t size = 0;
    const unsigned char* data = render::embedded_font_data(size);
    ImFontConfig cfg;
    cfg.FontDataOwnedByAtlas = false;  // static storage in the binary
    cfg.OversampleH = 3;
    cfg.OversampleV = 1;
    cfg.PixelSnapH = true;
    static const ImWchar ranges[] = {0x0020, 0x00FF, 0x2013, 0x2026, 0x2190, 0x2193, 0x25B6, 0x25C0, 0x25CF, 0x25CF, 0};
    ImFont* font =
        io.Fonts->AddFontFromMemoryTTF(const_cast<unsigned char*>(data), static_cast<int>(size), size_px, &cfg, ranges);
    return font ? font : io.Fonts->AddFontDefault();
}

float ui_font_size(int window_height) {
    return std::clamp(std::round(16.0f + (window_height - 720) * (3.0f / 360.0f)), 15.0f, 20.0f);
}

void section_heading(const char* title) {
    ImGui::Dummy(ImVec2(0, 2));
    ImGui::TextDisabled("%s", title);
    ImGui::Separator();
}

}  // namespace rosemotion::editor
