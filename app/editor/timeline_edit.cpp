// Editing on the timeline (issue 11): the in/out range, the cut points
// between a clip's segments and the labelled markers drawn over the strip;
// the draggable in/out and marker handles on the ruler; the edit keys and
// the Edit menu. Every change goes through EditorApp::edit (EditSession
// commands); a drag is one history step (EditSession::begin_gesture).
#include "editor/editor_app.hpp"
#include "editor/theme.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace rosemotion::editor {

namespace {

constexpr ImU32 kInOut = palette::rgba(92, 200, 190);  // in/out brackets and range
constexpr ImU32 kInOutBand = palette::rgba(92, 200, 190, 46);
constexpr ImU32 kOutside = palette::rgba(10, 11, 13, 130);  // dims what lies outside in/out
constexpr ImU32 kCut = palette::rgba(235, 110, 90);
constexpr ImU32 kMarker = palette::rgba(245, 200, 90);

// The x of a clip position on the timeline.
float x_of_position(const TimelineGeometry& g, const MotionSource& s, int p) {
    return std::round(g.x_of(s.time_s(p))) + 0.5f;
}

std::string marker_name(const Marker& m) { return m.label.empty() ? "Marker " + std::to_string(m.id) : m.label; }

}  // namespace

// Drawn over the lanes, under the playhead.
void EditorApp::draw_edit_overlay(ImDrawList* dl, float ruler_h) {
    const TimelineGeometry& g = timeline_;
    const ClipSource& s = *source_;
    const Clip& c = s.clip();
    const float font = ImGui::GetFontSize();
    dl->PushClipRect(ImVec2(g.x0, g.y0), ImVec2(g.x1, g.y1), true);
    // In/out: everything outside is dimmed; a band on the ruler and brackets mark the range.
    const float xi = x_of_position(g, s, c.in()), xo = x_of_position(g, s, c.out());
    if (c.has_in_out()) {
        dl->AddRectFilled(ImVec2(g.x0, g.y0 + ruler_h), ImVec2(xi, g.y1), kOutside);
        dl->AddRectFilled(ImVec2(xo, g.y0 + ruler_h), ImVec2(g.x1, g.y1), kOutside);
        dl->AddRectFilled(ImVec2(xi, g.y0 + ruler_h - 6), ImVec2(xo, g.y0 + ruler_h), kInOutBand);
        const float w = std::round(font * 0.45f);
        for (int side = 0; side < 2; ++side) {
            const float x = side == 0 ? xi : xo, d = side == 0 ? w : -w;
            dl->AddLine(ImVec2(x, g.y0 + 2), ImVec2(x, g.y1), kInOut, 2);
            dl->AddLine(ImVec2(x, g.y0 + 2), ImVec2(x + d, g.y0 + 2), kInOut, 2);
            dl->AddLine(ImVec2(x, g.y0 + ruler_h - 1), ImVec2(x + d, g.y0 + ruler_h - 1), kInOut, 2);
        }
    }
    // Cut points: where one segment ends and the next begins.
    for (int i = 1; i < static_cast<int>(c.segments().size()); ++i) {
        const int p = c.segment_start(i);
        const float x = std::round(0.5f * (g.x_of(s.time_s(p - 1)) + g.x_of(s.time_s(p)))) + 0.5f;
        for (float y = g.y0 + ruler_h; y < g.y1; y += 6)
            dl->AddLine(ImVec2(x, y), ImVec2(x, std::min(y + 3, g.y1)), kCut, 1.5f);
        const float r = std::round(font * 0.3f);
        const float yc = g.y0 + ruler_h;
        dl->AddQuadFilled(ImVec2(x, yc - r), ImVec2(x + r, yc), ImVec2(x, yc + r), ImVec2(x - r, yc), kCut);
    }
    // Markers: a flag on the ruler with its label and a faint line down the lanes.
    for (const Marker& m : c.markers()) {
        const float x = x_of_position(g, s, c.marker_position(m));
        const bool hot = m.id == drag_marker_ || m.id == popup_marker_;
        dl->AddLine(ImVec2(x, g.y0 + ruler_h), ImVec2(x, g.y1), palette::rgba(245, 200, 90, hot ? 200 : 90), 1);
        const float h = std::round(font * 0.75f);
        const float top = g.y0 + ruler_h - h - 2;
        dl->AddTriangleFilled(ImVec2(x - h * 0.5f, top), ImVec2(x + h * 0.5f, top), ImVec2(x, top + h), kMarker);
        const std::string name = marker_name(m);
        const ImVec2 ts = ImGui::CalcTextSize(name.c_str());
        const ImVec2 a(x + h * 0.5f + 3, top - 1), b(a.x + ts.x + 8, top + ts.y + 1);
        dl->AddRectFilled(a, b, palette::rgba(20, 21, 24, 215), 3);
        dl->AddText(ImVec2(a.x + 4, a.y + 1), hot ? palette::kText : kMarker, name.c_str());
    }
    dl->PopClipRect();
}

// Handles on the ruler, submitted before the strip's scrub button so they
// take the mouse where they are: the in and out brackets and each marker's
// flag drag (one history step per drag); a marker's right click or double
// click opens its rename/delete popup.
void EditorApp::edit_handles(float ruler_h) {
    const TimelineGeometry& g = timeline_;
    const ClipSource& s = *source_;
    const ImGuiIO& io = ImGui::GetIO();
    const float font = ImGui::GetFontSize();
    auto mouse_position = [&] { return s.nearest_frame(std::clamp(g.time_at(io.MousePos.x), g.t0, g.t1)); };
    auto gesture = [&] {
        if (ImGui::IsItemActivated()) {
            session().end_gesture();
            session().begin_gesture();
            gesture_ = true;
        }
        if (ImGui::IsItemDeactivated()) {
            session().end_gesture();
            gesture_ = false;
        }
    };
    const Clip& c = s.clip();
    if (c.has_in_out()) {
        for (int side = 0; side < 2; ++side) {
            const float x = x_of_position(g, s, side == 0 ? c.in() : c.out());
            const float w = std::round(font * 0.6f);
            ImGui::SetCursorScreenPos(ImVec2(side == 0 ? x - 3 : x - w + 3, g.y0));
            ImGui::InvisibleButton(side == 0 ? "##in" : "##out", ImVec2(w, ruler_h));
            if (ImGui::IsItemHovered() || ImGui::IsItemActive()) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
            if (ImGui::IsItemHovered() && !ImGui::IsItemActive())
                ImGui::SetTooltip(side == 0 ? "In: frame %d (drag; I sets it at the playhead)"
                                            : "Out: frame %d (drag; O sets it at the playhead)",
                                  (side == 0 ? c.in() : c.out()) + 1);
            gesture();
            if (ImGui::IsItemActive() && io.MouseDelta.x != 0) {
                const int p = mouse_position();
                const Clip& now = source_->clip();
                edit([&](EditSession& e) {
                    if (side == 0)
                        e.set_in_out(std::min(p, now.out()), now.out());
                    else
                        e.set_in_out(now.in(), std::max(p, now.in()));
                });
            }
        }
    }
    const std::vector<Marker> markers = c.markers();  // a drag changes the list
    for (const Marker& m : markers) {
        const float x = x_of_position(g, s, c.marker_position(m));
        const float h = std::round(font * 0.75f);
        ImGui::SetCursorScreenPos(ImVec2(x - h * 0.6f, g.y0 + ruler_h - h - 3));
        ImGui::PushID(m.id);
        ImGui::InvisibleButton("##marker", ImVec2(h * 1.2f, h + 3));
        gesture();
        if (ImGui::IsItemActivated()) drag_marker_ = m.id;
        if (ImGui::IsItemHovered() && !ImGui::IsItemActive())
            ImGui::SetTooltip("%s: frame %d (drag to move, right click to rename or delete)", marker_name(m).c_str(),
                              c.marker_position(m) + 1);
        if (ImGui::IsItemActive() && io.MouseDelta.x != 0) {
            const int p = mouse_position();
            if (p != source_->clip().marker_position(m)) edit([&](EditSession& e) { e.move_marker(m.id, p); });
        }
        if (ImGui::IsItemDeactivated()) drag_marker_ = -1;
        if (ImGui::IsItemClicked(ImGuiMouseButton_Right) ||
            (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))) {
            popup_marker_ = m.id;
            std::snprintf(marker_label_, sizeof marker_label_, "%s", marker_name(m).c_str());
            ImGui::OpenPopup("##marker_popup");
        }
        ImGui::PopID();
        if (popup_marker_ == m.id) {
            ImGui::PushID(m.id);
            draw_marker_popup();
            ImGui::PopID();
        }
    }
}

// Rename (Enter) or delete the marker popup_marker_.
void EditorApp::draw_marker_popup() {
    if (!ImGui::BeginPopup("##marker_popup")) {
        popup_marker_ = -1;
        return;
    }
    const int id = popup_marker_;
    ImGui::TextDisabled("Marker");
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 14);
    if (ImGui::InputText("##label", marker_label_, sizeof marker_label_, ImGuiInputTextFlags_EnterReturnsTrue)) {
        const std::string label = marker_label_;
        edit([&](EditSession& e) { e.rename_marker(id, label); });
        ImGui::CloseCurrentPopup();
    }
    if (ImGui::Button("Rename")) {
        const std::string label = marker_label_;
        edit([&](EditSession& e) { e.rename_marker(id, label); });
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Delete")) {
        edit([&](EditSession& e) { e.delete_marker(id); });
        popup_marker_ = -1;
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

void EditorApp::edit_shortcuts() {
    const ImGuiIO& io = ImGui::GetIO();
    const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
    auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
    const int p = transport_.frame();
    const Clip& c = source_->clip();
    if (ctrl) {
        if (pressed(GLFW_KEY_Z) && !shift && session().can_undo()) edit([](EditSession& e) { e.undo(); });
        if (((pressed(GLFW_KEY_Z) && shift) || pressed(GLFW_KEY_Y)) && session().can_redo())
            edit([](EditSession& e) { e.redo(); });
        if (pressed(GLFW_KEY_S)) save_edit();
        return;
    }
    if (pressed(GLFW_KEY_I)) edit([&](EditSession& e) { e.set_in_out(p, std::max(p, c.out())); });
    if (pressed(GLFW_KEY_O)) edit([&](EditSession& e) { e.set_in_out(std::min(p, c.in()), p); });
    if (pressed(GLFW_KEY_M))
        edit([&](EditSession& e) { e.add_marker(p, "Marker " + std::to_string(e.state().next_marker_id)); });
    if (pressed(GLFW_KEY_DELETE) || pressed(GLFW_KEY_X)) {
        if (!c.has_in_out())
            edit_message_ = "Set in and out first (I, O): Delete cuts that range";
        else {
            const int in = c.in(), out = c.out();
            if (edit([&](EditSession& e) { e.cut(in, out); }))
                transport_.seek_frame(std::min(in, source_->frames() - 1), *source_);
        }
    }
    if (pressed(GLFW_KEY_T)) {
        if (!c.has_in_out())
            edit_message_ = "Set in and out first (I, O): T keeps only that range";
        else {
            const int in = c.in(), out = c.out();
            if (edit([&](EditSession& e) { e.trim(in, out); })) transport_.seek_frame(0, *source_);
        }
    }
    if (pressed(GLFW_KEY_S)) edit([&](EditSession& e) { e.split(p); });
}

// The Edit menu (between File and View).
void EditorApp::draw_edit_menu() {
    if (!ImGui::BeginMenu("Edit")) return;
    EditSession& e = session();
    const Clip& c = source_->clip();
    const int p = transport_.frame();
    const History& h = e.history();
    std::string undo = "Undo", redo = "Redo";
    if (h.can_undo()) undo += " " + h.done(h.done_count() - 1).label();
    if (h.can_redo()) redo += " " + h.undone(0).label();
    if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, h.can_undo())) edit([](EditSession& s) { s.undo(); });
    if (ImGui::MenuItem(redo.c_str(), "Ctrl+Shift+Z", false, h.can_redo())) edit([](EditSession& s) { s.redo(); });
    ImGui::Separator();
    if (ImGui::MenuItem("Set in at playhead", "I"))
        edit([&](EditSession& s) { s.set_in_out(p, std::max(p, c.out())); });
    if (ImGui::MenuItem("Set out at playhead", "O"))
        edit([&](EditSession& s) { s.set_in_out(std::min(p, c.in()), p); });
    if (ImGui::MenuItem("Clear in/out", nullptr, false, c.has_in_out()))
        edit([&](EditSession& s) { s.set_in_out(0, c.frames() - 1); });
    ImGui::Separator();
    const int in = c.in(), out = c.out();
    if (ImGui::MenuItem("Cut in/out range", "Delete", false, c.has_in_out()))
        edit([&](EditSession& s) { s.cut(in, out); });
    if (ImGui::MenuItem("Trim to in/out range", "T", false, c.has_in_out()))
        edit([&](EditSession& s) { s.trim(in, out); });
    if (ImGui::MenuItem("Split at playhead", "S", false, p > 0)) edit([&](EditSession& s) { s.split(p); });
    if (ImGui::MenuItem("Add marker at playhead", "M"))
        edit([&](EditSession& s) { s.add_marker(p, "Marker " + std::to_string(s.state().next_marker_id)); });
    ImGui::EndMenu();
}

}  // namespace rosemotion::editor
