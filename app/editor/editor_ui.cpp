// The editor's panels. Sections: layout, menu bar, viewport, side panel,
// transport bar (with its drawn icons), timeline, status bar, help overlay.
// Panels read the model (source, transport, viewport) and change it only
// through Transport / Viewport3D calls.
#include "editor/curves_panel.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"
#include "editor/theme.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace rosemotion::editor {

namespace {

constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize |
                                         ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                                         ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;

void place(const LayoutRects::Rect& r) {
    ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
    ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
}

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

// "12.345 s" / "1:02.345" for the transport and the status bar.
std::string clock_text(double t) {
    char b[32];
    if (t < 60)
        std::snprintf(b, sizeof b, "%.3f s", t);
    else
        std::snprintf(b, sizeof b, "%d:%06.3f", static_cast<int>(t / 60), std::fmod(t, 60.0));
    return b;
}

// A small uppercase section title with a rule under it.
void section(const char* title) {
    ImGui::Dummy(ImVec2(0, 2));
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextUnformatted(title);
    ImGui::PopStyleColor();
    ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::GetWindowDrawList()->AddLine(ImVec2(p.x, p.y - 3), ImVec2(p.x + ImGui::GetContentRegionAvail().x, p.y - 3),
                                        palette::kBorder);
    ImGui::Dummy(ImVec2(0, 1));
}

// Two-column key/value rows of the side panel.
void info_row(const char* key, const std::string& value) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextUnformatted(key);
    ImGui::PopStyleColor();
    ImGui::TableSetColumnIndex(1);
    ImGui::TextUnformatted(value.c_str());
}

void tooltip(const char* text) {
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

enum class Icon { ToStart, StepBack, Play, Pause, StepForward, ToEnd };

// A square button with a drawn transport icon (no icon font is needed).
bool icon_button(const char* id, Icon icon, float size, bool accent = false) {
    if (accent) {
        ImGui::PushStyleColor(ImGuiCol_Button, ImGui::ColorConvertU32ToFloat4(palette::kAccent));
        ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.40f, 0.65f, 1.0f, 1.0f));
    }
    bool pressed = ImGui::Button(id, ImVec2(size, size));
    if (accent) ImGui::PopStyleColor(2);
    ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    ImVec2 c((a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f);
    const float s = size * 0.22f;
    const ImU32 col = palette::kText;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    auto tri_right = [&](float cx) {
        dl->AddTriangleFilled(ImVec2(cx - s * 0.8f, c.y - s), ImVec2(cx - s * 0.8f, c.y + s),
                              ImVec2(cx + s * 0.9f, c.y), col);
    };
    auto tri_left = [&](float cx) {
        dl->AddTriangleFilled(ImVec2(cx + s * 0.8f, c.y - s), ImVec2(cx + s * 0.8f, c.y + s),
                              ImVec2(cx - s * 0.9f, c.y), col);
    };
    const float bar = std::max(2.0f, s * 0.32f);
    switch (icon) {
        case Icon::Play:
            tri_right(c.x + s * 0.1f);
            break;
        case Icon::Pause:
            dl->AddRectFilled(ImVec2(c.x - s * 0.75f, c.y - s), ImVec2(c.x - s * 0.75f + bar * 1.3f, c.y + s), col);
            dl->AddRectFilled(ImVec2(c.x + s * 0.75f - bar * 1.3f, c.y - s), ImVec2(c.x + s * 0.75f, c.y + s), col);
            break;
        case Icon::StepBack:
            tri_left(c.x + s * 0.25f);
            dl->AddRectFilled(ImVec2(c.x - s * 0.95f, c.y - s), ImVec2(c.x - s * 0.95f + bar, c.y + s), col);
            break;
        case Icon::StepForward:
            tri_right(c.x - s * 0.25f);
            dl->AddRectFilled(ImVec2(c.x + s * 0.95f - bar, c.y - s), ImVec2(c.x + s * 0.95f, c.y + s), col);
            break;
        case Icon::ToStart:
            tri_left(c.x + s * 0.5f);
            tri_left(c.x - s * 0.45f);
            break;
        case Icon::ToEnd:
            tri_right(c.x - s * 0.5f);
            tri_right(c.x + s * 0.45f);
            break;
    }
    return pressed;
}

// A ruler step (seconds) whose major ticks are at least `min_px` apart.
double ruler_step(double px_per_s, double min_px) {
    static const double steps[] = {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1,    2,
                                   5,     10,    15,    30,   60,   120,  300, 600, 900, 1800, 3600};
    for (double s : steps)
        if (s * px_per_s >= min_px) return s;
    return 7200;
}

}  // namespace

// ---- layout -------------------------------------------------------------------------------

void EditorApp::draw_ui(double dt_s) {
    const ImGuiIO& io = ImGui::GetIO();
    const float W = io.DisplaySize.x, H = io.DisplaySize.y;
    const float font = ImGui::GetFontSize();
    const ImGuiStyle& st = ImGui::GetStyle();
    const float menu_h = draw_menu_bar();
    const float status_h = std::round(font + 10);
    const float timeline_h = std::round(font * 6.4f + 2 * st.WindowPadding.y);
    const float transport_h = std::round(ImGui::GetFrameHeight() * 1.35f + 2 * 8);
    const float side_w = std::round(std::clamp(W * 0.25f, 300.0f, 440.0f));
    float top_h = std::max(1.0f, H - menu_h - transport_h - timeline_h - status_h);
    // Under the viewport: the curves, then the AnyBody results (live_hooks.cpp).
    // With both, each gets less, so the viewport keeps nearly half the height.
    const float stack_h = top_h;
    const bool results = results_height(stack_h) > 0;
    const float curves_h = curves_shown_ ? std::round(stack_h * (results ? 0.30f : 0.45f)) : 0;
    const float results_h = results ? (curves_shown_ ? std::round(stack_h * 0.25f) : results_height(stack_h)) : 0;
    top_h = stack_h - curves_h - results_h;
    // The side panel runs the full height on the right (at 1280x720 its
    // sections and the history fit); viewport, curves, transport and timeline
    // share the width left of it, so the curves and the timeline keep one x axis.
    const float main_w = W - side_w;
    layout_.menu = {0, 0, W, menu_h};
    layout_.viewport = {0, menu_h, main_w, top_h};
    layout_.side = {main_w, menu_h, side_w, H - menu_h - status_h};
    layout_.transport = {0, menu_h + top_h + curves_h + results_h, main_w, transport_h};
    layout_.timeline = {0, menu_h + top_h + curves_h + results_h + transport_h, main_w, timeline_h};
    layout_.status = {0, H - status_h, W, status_h};
    // The timeline and transport first: a seek there shows in this frame's viewport.
    draw_transport(layout_.transport);
    draw_timeline(layout_.timeline);
    if (curves_shown_) draw_curves({0, menu_h + top_h, main_w, curves_h});
    if (results_h > 0) draw_results({0, menu_h + top_h + curves_h, main_w, results_h});
    draw_side_panel(layout_.side);
    draw_viewport(layout_.viewport);
    draw_status(layout_.status, dt_s);
    // The frame lists only while the window is open (a 1-hour take's are 432,000 entries).
    const bool listing = export_->open;
    export_->draw(
        angles_, listing ? range_frames() : std::vector<int>{}, listing ? range_positions() : std::vector<int>{},
        [this](int w, int h) { return viewport_->snapshot(transport_.frame(), w, h); }, picture_fns());
    if (help_open_) draw_help();
    draw_file_dialogs();
    if (!error_.empty() || ImGui::IsPopupOpen("Could not open the file")) draw_error();
}

// ---- menu bar -----------------------------------------------------------------------------

float EditorApp::draw_menu_bar() {
    float h = ImGui::GetFrameHeight();
    ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(10, 6));
    if (ImGui::BeginMainMenuBar()) {
        h = ImGui::GetWindowSize().y;
        draw_file_menu();
        draw_edit_menu();
        if (ImGui::BeginMenu("View")) {
            if (ImGui::MenuItem("Front", "1")) viewport_->apply_preset(render::ViewPreset::Front);
            if (ImGui::MenuItem("Side", "2")) viewport_->apply_preset(render::ViewPreset::Side);
            if (ImGui::MenuItem("Top", "3")) viewport_->apply_preset(render::ViewPreset::Top);
            if (ImGui::MenuItem("Sensor (from below)", "4")) viewport_->apply_preset(render::ViewPreset::Sensor);
            ImGui::Separator();
            if (ImGui::MenuItem("Frame the hand", "F")) viewport_->frame_figures(transport_.frame());
            if (ImGui::MenuItem("Frame the whole take")) viewport_->frame_take();
            ImGui::Separator();
            ImGui::MenuItem("Grid", "G", &viewport_->options().grid);
            ImGui::MenuItem("Orientation gizmo", nullptr, &viewport_->options().axes);
            ImGui::MenuItem("Joint labels", nullptr, &viewport_->options().labels);
            if (ImGui::MenuItem("Joint-angle curves", "C", &curves_shown_)) curves_chosen_ = true;
            draw_live_menu();  // the capture and AnyBody panels (live_hooks.cpp)
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("Playback")) {
            if (ImGui::MenuItem(transport_.playing() ? "Pause" : "Play", "Space")) transport_.toggle_playing(*source_);
            if (ImGui::MenuItem("Previous frame", "Left")) transport_.step(-1, *source_);
            if (ImGui::MenuItem("Next frame", "Right")) transport_.step(+1, *source_);
            if (ImGui::MenuItem("Go to start", "Home")) transport_.seek_frame(0, *source_);
            if (ImGui::MenuItem("Go to end", "End")) transport_.seek_frame(source_->frames() - 1, *source_);
            ImGui::Separator();
            bool loop = transport_.loop();
            if (ImGui::MenuItem("Loop", nullptr, &loop)) transport_.set_loop(loop);
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("Help")) {
            if (ImGui::MenuItem("Keyboard shortcuts", "F1")) help_open_ = true;
            ImGui::EndMenu();
        }
        // The file's name, centred in the bar.
        // (a dot after it while the edit has unsaved changes)
        std::string title = file_name(source_->path()) + (session().modified() ? "  \xE2\x97\x8F" : "");
        float tw = ImGui::CalcTextSize(title.c_str()).x;
        ImGui::SetCursorPosX(std::max(ImGui::GetCursorPosX() + 20, (ImGui::GetWindowWidth() - tw) * 0.5f));
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        ImGui::TextUnformatted(title.c_str());
        ImGui::PopStyleColor();
        ImGui::EndMainMenuBar();
    }
    ImGui::PopStyleVar();
    return h;
}

// ---- viewport -----------------------------------------------------------------------------

void EditorApp::draw_viewport(const LayoutRects::Rect& r) {
    place(r);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::Begin("Viewport", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    ImGui::PopStyleVar();
    const bool live = draw_live_viewport(r);  // a live source's newest frame (live_hooks.cpp)
    if (!live) viewport_->draw(transport_.frame(), r.w, r.h);
    ImGui::SetItemAllowOverlap();

    // Overlays: where we are (top-left) and the view presets (top-right).
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float pad = 12;
    char where[128];
    std::snprintf(where, sizeof where, "Frame %d  \xC2\xB7  %s", transport_.frame() + 1,
                  clock_text(transport_.time_s()).c_str());
    const ImVec2 ws = ImGui::CalcTextSize(where);
    if (!live) {
        dl->AddRectFilled(ImVec2(r.x + pad - 8, r.y + pad - 4), ImVec2(r.x + pad + ws.x + 8, r.y + pad + ws.y + 4),
                          palette::rgba(20, 21, 24, 190), 4);
        dl->AddText(ImVec2(r.x + pad, r.y + pad), palette::kText, where);
        if (source_->hands_in_frame(transport_.frame()) == 0)
            dl->AddText(ImVec2(r.x + pad, r.y + pad + ImGui::GetFontSize() * 1.4f), palette::kAbsent,
                        "no hand tracked in this frame");
        draw_joint_readout(r);
    }

    const char* names[] = {"Front", "Side", "Top", "Sensor"};
    const render::ViewPreset presets[] = {render::ViewPreset::Front, render::ViewPreset::Side, render::ViewPreset::Top,
                                          render::ViewPreset::Sensor};
    const char* tips[] = {"Front view (1)", "Side view (2)", "Top view (3)", "From below, as the sensor sees (4)"};
    float total = 0;
    for (const char* n : names) total += ImGui::CalcTextSize(n).x + 2 * 8 + 4;
    total += ImGui::CalcTextSize("Frame").x + 2 * 8 + 12;
    ImGui::SetCursorScreenPos(ImVec2(r.x + r.w - pad - total, r.y + pad - 2));
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(4, 4));
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.20f, 0.21f, 0.24f, 0.85f));
    for (int i = 0; i < 4; ++i) {
        if (i) ImGui::SameLine();
        if (ImGui::Button(names[i])) viewport_->apply_preset(presets[i]);
        tooltip(tips[i]);
    }
    ImGui::SameLine(0, 12);
    if (ImGui::Button("Frame")) viewport_->frame_figures(transport_.frame());
    tooltip("Fit this frame's figure in the view (F)");
    ImGui::PopStyleColor();
    ImGui::PopStyleVar();
    ImGui::End();
}

// ---- side panel ---------------------------------------------------------------------------

void EditorApp::draw_side_panel(const LayoutRects::Rect& r) {
    place(r);
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImGui::ColorConvertU32ToFloat4(palette::kPanel));
    ImGui::Begin("Inspector", nullptr, kPanelFlags);
    ImGui::PopStyleColor();
    // A hairline between viewport and panel.
    ImGui::GetWindowDrawList()->AddLine(ImVec2(r.x, r.y), ImVec2(r.x, r.y + r.h), palette::kBorder);
    if (draw_live_side(r)) {  // the Capture or AnyBody tab (live_hooks.cpp)
        ImGui::End();
        return;
    }

    const MotionSource& s = *source_;
    ImGui::PushStyleVar(ImGuiStyleVar_CellPadding, ImVec2(4, 1));
    section("TAKE");
    if (ImGui::BeginTable("take", 2, ImGuiTableFlags_SizingStretchProp)) {
        ImGui::TableSetupColumn("k", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFontSize() * 4.8f);
        ImGui::TableSetupColumn("v", ImGuiTableColumnFlags_WidthStretch);
        info_row("File", file_name(s.path()));
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", s.path().c_str());
        info_row("Kind", s.frames() > 1 ? s.kind() + fmt("  \xC2\xB7  %.1f Hz", 1.0 / s.mean_interval_s()) : s.kind());
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("The mean frame rate (Leap intervals vary)");
        info_row("Length", std::to_string(s.frames()) + " frames  \xC2\xB7  " + clock_text(s.duration_s()));
        if (s.is_hand()) {
            info_row("Tracked", fmt("%.1f %% of frames", lanes().tracked_percent));
        }
        // What the reader noticed, one line (the whole text on hover and in the status bar).
        if (!s.warnings().empty()) {
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::TextDisabled("Notes");
            ImGui::TableSetColumnIndex(1);
            ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.93f, 0.74f, 0.38f, 1));
            std::string first = s.warnings().front();
            const std::size_t cut = first.find_first_of("(:;,");
            if (cut != std::string::npos && cut > 8) first = first.substr(0, cut);
            ImGui::TextUnformatted(
                (s.warnings().size() > 1 ? first + " (+" + std::to_string(s.warnings().size() - 1) + ")" : first)
                    .c_str());
            ImGui::PopStyleColor();
            if (ImGui::IsItemHovered()) {
                std::string all;
                for (const std::string& w : s.warnings()) all += w + "\n";
                ImGui::SetTooltip("%s", all.c_str());
            }
        }
        ImGui::EndTable();
    }

    section("FRAME");
    if (ImGui::BeginTable("frame", 2, ImGuiTableFlags_SizingStretchProp)) {
        ImGui::TableSetupColumn("k", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFontSize() * 4.8f);
        ImGui::TableSetupColumn("v", ImGuiTableColumnFlags_WidthStretch);
        const int f = transport_.frame();
        info_row("Frame", std::to_string(f + 1) + " of " + std::to_string(s.frames()) + "  \xC2\xB7  at " +
                              clock_text(source_->file().time_s(source_->source_frame(f))));
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("The clip's frame and its time in the recording (before any cut)");
        if (s.is_hand()) {
            const std::string sides = s.hand_sides(f);
            info_row("Hands", sides.empty() ? std::string("none tracked")
                                            : sides + "  \xC2\xB7  confidence " + fmt("%.2f", s.confidence(f)));
        }
        ImGui::EndTable();
    }
    ImGui::PopStyleVar();

    section("VIEW");
    draw_view_section();

    // Last: the history fills what is left of the panel.
    section("HISTORY");
    draw_history_panel();
    ImGui::End();
}

// ---- transport bar ------------------------------------------------------------------------

void EditorApp::draw_transport(const LayoutRects::Rect& r) {
    place(r);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(12, 8));
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImGui::ColorConvertU32ToFloat4(palette::kPanel));
    ImGui::Begin("Transport", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar);
    ImGui::PopStyleColor();
    ImGui::PopStyleVar();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddLine(ImVec2(r.x, r.y), ImVec2(r.x + r.w, r.y), palette::kBorder);

    const float size = std::round(ImGui::GetFrameHeight() * 1.35f);
    const MotionSource& s = *source_;
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(4, 4));
    if (icon_button("##start", Icon::ToStart, size)) transport_.seek_frame(0, s);
    tooltip("Go to start (Home)");
    ImGui::SameLine();
    if (icon_button("##back", Icon::StepBack, size)) transport_.step(-1, s);
    tooltip("Previous frame (Left)");
    ImGui::SameLine();
    if (icon_button("##play", transport_.playing() ? Icon::Pause : Icon::Play, size, true))
        transport_.toggle_playing(s);
    tooltip(transport_.playing() ? "Pause (Space)" : "Play (Space)");
    ImGui::SameLine();
    if (icon_button("##fwd", Icon::StepForward, size)) transport_.step(+1, s);
    tooltip("Next frame (Right)");
    ImGui::SameLine();
    if (icon_button("##end", Icon::ToEnd, size)) transport_.seek_frame(s.frames() - 1, s);
    tooltip("Go to end (End)");
    ImGui::PopStyleVar();

    // Time and frame, vertically centred on the buttons.
    const float text_y = ImGui::GetCursorPosY();
    ImGui::SameLine(0, 20);
    const float base_y = ImGui::GetCursorPosY() + (size - ImGui::GetFontSize()) * 0.5f;
    ImGui::SetCursorPosY(base_y);
    ImGui::TextUnformatted(clock_text(transport_.time_s()).c_str());
    ImGui::SameLine(0, 4);
    ImGui::SetCursorPosY(base_y);
    ImGui::TextDisabled("/ %s", clock_text(s.duration_s()).c_str());
    ImGui::SameLine(0, 24);
    ImGui::SetCursorPosY(base_y);
    ImGui::Text("Frame %d", transport_.frame() + 1);
    ImGui::SameLine(0, 4);
    ImGui::SetCursorPosY(base_y);
    ImGui::TextDisabled("/ %d", s.frames());
    (void)text_y;

    // Speed and loop on the right.
    const float combo_w = ImGui::GetFontSize() * 5.5f;
    const float right_w =
        combo_w + ImGui::CalcTextSize("Loop").x + ImGui::GetFrameHeight() + 40 + ImGui::CalcTextSize("Speed").x;
    ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20, r.w - 12 - right_w));
    ImGui::SetCursorPosY((size - ImGui::GetFrameHeight()) * 0.5f + 8);
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("Speed");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(combo_w);
    static const double speeds[] = {0.1, 0.25, 0.5, 1, 1.5, 2, 4};
    char cur[16];
    std::snprintf(cur, sizeof cur, "%g\xC3\x97", transport_.speed());
    if (ImGui::BeginCombo("##speed", cur)) {
        for (double v : speeds) {
            char label[16];
            std::snprintf(label, sizeof label, "%g\xC3\x97", v);
            if (ImGui::Selectable(label, std::abs(v - transport_.speed()) < 1e-9)) transport_.set_speed(v);
        }
        ImGui::EndCombo();
    }
    tooltip("Playback speed (real time = 1x)");
    ImGui::SameLine(0, 16);
    bool loop = transport_.loop();
    if (ImGui::Checkbox("Loop", &loop)) transport_.set_loop(loop);
    ImGui::End();
}

// ---- timeline -----------------------------------------------------------------------------

namespace {

// Seconds ticks and labels along the top of the strip.
void draw_ruler(ImDrawList* dl, const TimelineGeometry& g, float font, float ruler_h) {
    const double px_per_s = (g.x1 - g.x0) / (g.t1 - g.t0);
    const double major = ruler_step(px_per_s, font * 5.5);
    const int minors = 5;
    const long first = static_cast<long>(std::ceil(g.t0 / (major / minors) - 1e-9));
    for (long i = first;; ++i) {
        const double t = i * (major / minors);
        if (t > g.t1 + 1e-9) break;
        const float x = std::round(g.x_of(t)) + 0.5f;
        const bool is_major = i % minors == 0;
        dl->AddLine(ImVec2(x, g.y0 + ruler_h - (is_major ? ruler_h * 0.45f : ruler_h * 0.2f)),
                    ImVec2(x, g.y0 + ruler_h), is_major ? palette::kTextDim : palette::kBorder);
        if (is_major) {
            char label[32];
            const int decimals = major >= 1 ? 0 : major >= 0.1 ? 1 : major >= 0.01 ? 2 : 3;
            std::snprintf(label, sizeof label, "%.*f s", decimals, t);
            // A label that would run past the strip's end is left out (not cut off).
            if (x + 4 + ImGui::CalcTextSize(label).x <= g.x1)
                dl->AddText(ImVec2(x + 4, g.y0 + 3), palette::kTextDim, label);
        }
    }
    dl->AddLine(ImVec2(g.x0, g.y0 + ruler_h), ImVec2(g.x1, g.y0 + ruler_h), palette::kBorder);
}

// One small tick per frame once frames are far enough apart to tell.
void draw_frame_ticks(ImDrawList* dl, const MotionSource& s, const TimelineGeometry& g, float ruler_h) {
    const double px_per_frame = s.mean_interval_s() * (g.x1 - g.x0) / (g.t1 - g.t0);
    if (px_per_frame < 6) return;
    for (int f = s.frame_at(g.t0); f < s.frames() && s.time_s(f) <= g.t1; ++f) {
        const float x = std::round(g.x_of(s.time_s(f))) + 0.5f;
        dl->AddLine(ImVec2(x, g.y0 + ruler_h - 4), ImVec2(x, g.y0 + ruler_h), palette::rgba(140, 146, 156, 140));
    }
}

// Where the sensor tracked a hand: runs of positions with the same state.
void draw_presence_lane(ImDrawList* dl, const TimelineLanes& l, const TimelineGeometry& g, float y, float h) {
    const std::size_t runs = l.run_starts.size();
    for (std::size_t i = 0; i < runs; ++i) {
        const double ta = l.time_s[static_cast<std::size_t>(l.run_starts[i])];
        const double tb = i + 1 < runs ? l.time_s[static_cast<std::size_t>(l.run_starts[i + 1])] : g.t1;
        if (tb < g.t0 || ta > g.t1) continue;
        dl->AddRectFilled(ImVec2(g.x_of(ta), y), ImVec2(std::max(g.x_of(tb), g.x_of(ta) + 1), y + h),
                          l.run_present[i] ? palette::rgba(70, 150, 105, 200) : palette::rgba(190, 72, 76, 200), 2);
    }
}

// The sensor's tracking confidence as a min/max band per pixel column, so a
// long take draws in time proportional to its frames plus the strip's width.
void draw_confidence_lane(ImDrawList* dl, const TimelineLanes& l, const TimelineGeometry& g, float y, float h) {
    dl->AddLine(ImVec2(g.x0, y + 0.5f * h), ImVec2(g.x1, y + 0.5f * h), palette::rgba(255, 255, 255, 14));
    const int cols = std::max(1, static_cast<int>(g.x1 - g.x0));
    const std::vector<double>& t = l.time_s;
    const int n = static_cast<int>(t.size());
    int f = static_cast<int>(std::lower_bound(t.begin(), t.end(), g.t0) - t.begin());
    for (int c = 0; c < cols; ++c) {
        const double tb = g.time_at(g.x0 + c + 1);
        float lo = 2, hi = -1;
        for (; f < n && t[static_cast<std::size_t>(f)] < tb; ++f) {
            lo = std::min(lo, l.confidence[static_cast<std::size_t>(f)]);
            hi = std::max(hi, l.confidence[static_cast<std::size_t>(f)]);
        }
        if (hi < 0) {  // no frame starts in this column: the one shown
            const int shown = std::clamp(f - 1, 0, n - 1);
            lo = hi = l.confidence[static_cast<std::size_t>(shown)];
        }
        const float ya = y + h * (1 - hi), yb = std::max(y + h * (1 - lo), ya + 1.5f);
        const float x = g.x0 + c;
        dl->AddRectFilled(ImVec2(x, ya), ImVec2(x + 1, yb), palette::rgba(120, 170, 255, 220));
        dl->AddRectFilled(ImVec2(x, yb), ImVec2(x + 1, y + h), palette::rgba(77, 148, 255, 22));
    }
}

}  // namespace

// Zoom (wheel over the strip, around the time under the mouse; Ctrl finer)
// and pan (middle drag) of the visible range, kept inside the take; while
// playing, the view pages along when the playhead leaves it.
void EditorApp::navigate_timeline(double full) {
    const ImGuiIO& io = ImGui::GetIO();
    const TimelineGeometry& g = timeline_;
    double t0 = view_t0_, t1 = view_t1_;
    const double min_span = std::min(full, 8 * source_->mean_interval_s());
    if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
        const double anchor = g.time_at(io.MousePos.x);
        const double k = std::pow(io.KeyCtrl ? 0.95 : 0.8, static_cast<double>(io.MouseWheel));
        const double span = std::clamp((t1 - t0) * k, min_span, full);
        t0 = anchor - (anchor - t0) * span / (t1 - t0);
        t1 = t0 + span;
    }
    if (ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Middle) && !ImGui::IsItemActivated()) {
        const double dt = -io.MouseDelta.x * (t1 - t0) / (g.x1 - g.x0);
        t0 += dt;
        t1 += dt;
    }
    if (transport_.playing() && !scrubbing_ && (transport_.time_s() > t1 || transport_.time_s() < t0)) {
        const double span = t1 - t0;
        t0 = transport_.time_s();
        t1 = t0 + span;
    }
    const double span = std::min(t1 - t0, full);
    t0 = std::clamp(t0, 0.0, full - span);
    view_t0_ = t0;
    view_t1_ = t0 + span;
}

void EditorApp::draw_timeline(const LayoutRects::Rect& r) {
    place(r);
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImGui::ColorConvertU32ToFloat4(palette::kWindow));
    ImGui::Begin("Timeline", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    ImGui::PopStyleColor();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddLine(ImVec2(r.x, r.y), ImVec2(r.x + r.w, r.y), palette::kBorder);
    const MotionSource& s = *source_;
    const float font = ImGui::GetFontSize();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float label_w = std::round(font * 6.2f);
    const float ruler_h = std::round(font * 1.7f);
    const float lane_h = std::round(font * 1.25f);
    const float gap = 6;

    timeline_.x0 = origin.x + label_w;
    timeline_.x1 = origin.x + avail.x - 8;
    timeline_.y0 = origin.y;
    timeline_.y1 = origin.y + avail.y;
    const double full = s.duration_s() > 0 ? s.duration_s() : s.mean_interval_s();
    if (view_t1_ < 0) view_t0_ = 0, view_t1_ = full;
    timeline_.t0 = view_t0_;
    timeline_.t1 = view_t1_;
    const TimelineGeometry& g = timeline_;

    dl->AddRectFilled(ImVec2(g.x0, g.y0), ImVec2(g.x1, g.y1), palette::kTrack, 4);
    const float presence_y = g.y0 + ruler_h + gap;
    dl->AddText(ImVec2(origin.x, presence_y + (lane_h - font) * 0.5f), palette::kTextDim,
                s.is_hand() ? "Hands" : "Frames");
    dl->PushClipRect(ImVec2(g.x0, g.y0), ImVec2(g.x1, g.y1), true);
    draw_ruler(dl, g, font, ruler_h);
    draw_frame_ticks(dl, s, g, ruler_h);
    const TimelineLanes& lanes_now = lanes();  // gathered once per edit
    draw_presence_lane(dl, lanes_now, g, presence_y, lane_h);
    const float conf_y = presence_y + lane_h + gap;
    const float conf_h = std::max(4.0f, g.y1 - conf_y - 4);
    if (s.is_hand()) draw_confidence_lane(dl, lanes_now, g, conf_y, conf_h);
    dl->PopClipRect();
    if (s.is_hand()) dl->AddText(ImVec2(origin.x, conf_y + (conf_h - font) * 0.5f), palette::kTextDim, "Confidence");
    draw_edit_overlay(dl, ruler_h);
    edit_handles(ruler_h);  // before the scrub button: the handles take the mouse where they are

    // Scrub: press or drag anywhere on the strip; the playhead takes the frame under the mouse.
    ImGui::SetCursorScreenPos(ImVec2(g.x0, g.y0));
    ImGui::InvisibleButton("##timeline", ImVec2(std::max(1.0f, g.x1 - g.x0), std::max(1.0f, g.y1 - g.y0)),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle);
    const ImGuiIO& io = ImGui::GetIO();
    scrubbing_ = ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left);
    const double t_mouse = std::clamp(g.time_at(io.MousePos.x), g.t0, g.t1);
    if (scrubbing_) transport_.seek_frame(s.nearest_frame(t_mouse), s);
    navigate_timeline(full);
    if (ImGui::IsItemHovered() && !scrubbing_) {
        const int f = s.nearest_frame(t_mouse);
        const float x = g.x_of(s.time_s(f));
        dl->AddLine(ImVec2(x, g.y0), ImVec2(x, g.y1), palette::rgba(255, 255, 255, 60));
        ImGui::SetTooltip("Frame %d  \xC2\xB7  %s", f + 1, clock_text(s.time_s(f)).c_str());
    }

    // Playhead: a line over the strip and a handle on the ruler (when in view).
    const float px = std::round(timeline_.x_of(transport_.time_s())) + 0.5f;
    if (px >= g.x0 - 1 && px <= g.x1 + 1) {
        dl->AddLine(ImVec2(px, g.y0), ImVec2(px, g.y1), palette::kPlayhead, 2);
        const float hw = std::round(font * 0.45f);
        dl->AddTriangleFilled(ImVec2(px - hw, g.y0), ImVec2(px + hw, g.y0), ImVec2(px, g.y0 + hw * 1.3f),
                              palette::kPlayhead);
    }
    ImGui::End();
}

// ---- status bar ---------------------------------------------------------------------------

void EditorApp::draw_status(const LayoutRects::Rect& r, double dt_s) {
    if (dt_s > 0) fps_smoothed_ = fps_smoothed_ > 0 ? 0.9 * fps_smoothed_ + 0.1 / dt_s : 1 / dt_s;
    place(r);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(12, 5));
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImGui::ColorConvertU32ToFloat4(palette::rgba(24, 25, 29)));
    ImGui::Begin("Status", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar);
    ImGui::PopStyleColor();
    ImGui::PopStyleVar();
    const MotionSource& s = *source_;
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(palette::kTextDim));
    ImGui::Text("%s  \xC2\xB7  %s  \xC2\xB7  frame %d of %d  \xC2\xB7  %s", file_name(s.path()).c_str(),
                s.kind().c_str(), transport_.frame() + 1, s.frames(), clock_text(transport_.time_s()).c_str());
    if (!s.warnings().empty()) {
        ImGui::SameLine(0, 16);
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.95f, 0.75f, 0.35f, 1));
        ImGui::Text("%zu warning%s", s.warnings().size(), s.warnings().size() == 1 ? "" : "s");
        ImGui::PopStyleColor();
        if (ImGui::IsItemHovered()) {
            std::string all;
            for (const auto& w : s.warnings()) all += w + "\n";
            ImGui::SetTooltip("%s", all.c_str());
        }
    }
    char right[128];
    std::snprintf(right, sizeof right, "%s%s  \xC2\xB7  UI %.0f fps",
                  session().modified() ? "unsaved changes  \xC2\xB7  " : "",
                  transport_.playing() ? "playing" : "paused", fps_smoothed_);
    if (!edit_message_.empty()) {
        ImGui::SameLine(0, 16);
        // A long message (a saved file's full path) is shortened in the
        // middle so that it never runs under the right-hand text:
        // "Saved .../take.rmedit" keeps its first word and its end.
        const float room = r.w - 12 - ImGui::CalcTextSize(right).x - 24 - ImGui::GetCursorPosX();
        std::string msg = edit_message_;
        const std::size_t keep = std::min(msg.find(' ') + 1, msg.size());
        while (msg.size() > keep + 4 && ImGui::CalcTextSize(msg.c_str()).x > room) {
            const std::size_t cut = msg.compare(keep, 3, "...") == 0 ? keep + 3 : keep;
            msg = msg.substr(0, keep) + "..." + msg.substr(cut + 1);
        }
        ImGui::TextUnformatted(msg.c_str());
        if (msg != edit_message_ && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", edit_message_.c_str());
    }
    ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20, r.w - 12 - ImGui::CalcTextSize(right).x));
    ImGui::TextUnformatted(right);
    ImGui::PopStyleColor();
    ImGui::End();
}

// ---- help overlay -------------------------------------------------------------------------

void EditorApp::draw_help() {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.45f), ImGuiCond_Always,
                            ImVec2(0.5f, 0.5f));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(20, 16));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 6);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 1);
    if (ImGui::Begin("Keyboard shortcuts", &help_open_,
                     ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize |
                         ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove)) {
        static const char* rows[][2] = {
            {"Space", "play / pause"},
            {"Left / Right", "previous / next frame"},
            {"Home / End", "go to start / end"},
            {"1  2  3  4", "front, side, top, sensor view"},
            {"F", "frame the hand"},
            {"G", "grid on / off"},
            {"C", "joint-angle curves on / off"},
            {"Click a joint", "its angles, position, confidence"},
            {"Ctrl+O", "open a file"},
            {"Ctrl+E", "export"},
            {"Left drag", "orbit"},
            {"Shift+drag, middle drag", "pan"},
            {"Wheel", "zoom"},
            {"Click / drag the timeline", "scrub"},
            {"I / O", "set in / out at the playhead"},
            {"Delete  /  T", "cut / keep the in/out range"},
            {"S  /  M", "split / add a marker here"},
            {"Ctrl+Z / Ctrl+Shift+Z", "undo / redo"},
            {"Ctrl+S", "save the edit"},
            {"R", "record / stop (the Capture panel's source)"},
            {"F1  or  ?", "this overlay"},
            {"Ctrl+Q", "quit"},
        };
        if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_PadOuterX)) {
            for (auto& row : rows) {
                ImGui::TableNextRow();
                ImGui::TableSetColumnIndex(0);
                ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(palette::kAccent));
                ImGui::TextUnformatted(row[0]);
                ImGui::PopStyleColor();
                ImGui::TableSetColumnIndex(1);
                ImGui::TextUnformatted(row[1]);
            }
            ImGui::EndTable();
        }
    }
    ImGui::End();
    ImGui::PopStyleVar(3);
}

// ---- error box ----------------------------------------------------------------------------

// A modal box over the window: what failed (file and line), and OK.
void EditorApp::draw_error() {
    const ImGuiIO& io = ImGui::GetIO();
    if (!error_.empty() && !ImGui::IsPopupOpen("Could not open the file")) ImGui::OpenPopup("Could not open the file");
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.4f), ImGuiCond_Always,
                            ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(io.DisplaySize.x * 0.6f, ImGui::GetFontSize() * 36), 0));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(20, 16));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 1);
    if (ImGui::BeginPopupModal(
            "Could not open the file", nullptr,
            ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoResize)) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(palette::kAbsent));
        ImGui::TextWrapped("%s", error_.c_str());
        ImGui::PopStyleColor();
        ImGui::Dummy(ImVec2(0, 4));
        ImGui::TextDisabled("%s is still open.", file_name(source_->path()).c_str());
        ImGui::Dummy(ImVec2(0, 4));
        const float bw = ImGui::GetFontSize() * 6;
        ImGui::SetCursorPosX(ImGui::GetWindowWidth() - bw - ImGui::GetStyle().WindowPadding.x);
        if (ImGui::Button("OK", ImVec2(bw, 0)) || error_.empty()) {
            error_.clear();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
    ImGui::PopStyleVar(2);
}

}  // namespace rosemotion::editor
