// The editor's look: a dark theme (neutral greys, one blue accent) and the
// UI font (DejaVu Sans, embedded in the renderer) at a size readable at
// 1280x720 and 1920x1080.
#pragma once

#include <imgui.h>

namespace rosemotion::editor {

/// Colours the custom-drawn widgets (timeline, transport icons) share with the theme.
namespace palette {
constexpr ImU32 rgba(int r, int g, int b, int a = 255) {
    return static_cast<ImU32>(r) | static_cast<ImU32>(g) << 8 | static_cast<ImU32>(b) << 16 |
           static_cast<ImU32>(a) << 24;
}
inline constexpr ImU32 kWindow = rgba(32, 34, 38);
inline constexpr ImU32 kPanel = rgba(38, 40, 45);
inline constexpr ImU32 kTrack = rgba(26, 27, 31);
inline constexpr ImU32 kBorder = rgba(54, 57, 64);
inline constexpr ImU32 kText = rgba(222, 225, 230);
inline constexpr ImU32 kTextDim = rgba(140, 146, 156);
inline constexpr ImU32 kAccent = rgba(77, 148, 255);
inline constexpr ImU32 kAccentDim = rgba(77, 148, 255, 60);
inline constexpr ImU32 kPlayhead = rgba(255, 176, 59);
inline constexpr ImU32 kPresent = rgba(86, 180, 120);
inline constexpr ImU32 kAbsent = rgba(196, 78, 82);
}  // namespace palette

/// Applies the theme to the current ImGui context's style.
void apply_theme(ImGuiStyle& style);

/// Loads DejaVu Sans at `size_px` into the context's font atlas (Latin-1,
/// dashes, ellipsis, arrows) and returns it.
ImFont* load_ui_font(ImGuiIO& io, float size_px);

/// The font size for a window of this height: 16 px at 720, 19 px at 1080.
float ui_font_size(int window_height);
/// A side-panel section title: dim text over a separator (capture, AnyBody panels).
void section_heading(const char* title);

}  // namespace rosemotion::editor
