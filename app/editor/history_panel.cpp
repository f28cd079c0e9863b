// The side panel's EDIT section: the clips of the edit (a split makes two;
// click one to edit it) and the undo history, oldest first, from "Opened"
// to the newest step, the undone steps greyed after it. A click on an entry
// goes back, or forward (redo) to a greyed one, to just after that step
// (EditSession::go_to). The current step is kept in view.
#include "editor/editor_app.hpp"
#include "editor/theme.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

namespace rosemotion::editor {

void EditorApp::draw_history_panel() {
    EditSession& e = session();
    const EditState& st = e.state();
    if (st.clips.size() > 1) {
        ImGui::TextDisabled("Clips");
        for (int i = 0; i < static_cast<int>(st.clips.size()); ++i) {
            const Clip& c = st.clips[static_cast<std::size_t>(i)];
            std::string label = (c.name().empty() ? "Clip " + std::to_string(i + 1) : c.name()) + "  \xC2\xB7  " +
                                std::to_string(c.frames()) + " frames##clip" + std::to_string(i);
            if (ImGui::Selectable(label.c_str(), i == st.current) && i != st.current)
                edit([i](EditSession& s) { s.select_clip(i); });
        }
        ImGui::Dummy(ImVec2(0, 2));
    }
    const History& h = e.history();
    const int done = h.done_count(), total = done + h.undone_count();
    const float row = ImGui::GetTextLineHeightWithSpacing();
    // The rest of the side panel (HISTORY is its last section), at least 3.5 rows; it scrolls.
    const float height = std::max(row * 3.5f, ImGui::GetContentRegionAvail().y - ImGui::GetStyle().ItemSpacing.y - 1);
    // What of the list can be seen: the child's rectangle within the side panel's.
    const float panel_top = ImGui::GetWindowPos().y, panel_bottom = panel_top + ImGui::GetWindowHeight();
    ImGui::PushStyleColor(ImGuiCol_ChildBg, ImGui::ColorConvertU32ToFloat4(palette::kTrack));
    ImGui::PushStyleVar(ImGuiStyleVar_ChildRounding, 4);
    if (ImGui::BeginChild("##history", ImVec2(0, height), false)) {
        int go = -1;
        history_rows_.clear();
        const float clip_top = std::max(panel_top, ImGui::GetWindowPos().y);
        const float clip_bottom = std::min(panel_bottom, ImGui::GetWindowPos().y + ImGui::GetWindowHeight());
        for (int i = 0; i <= total; ++i) {
            // Entry i: the state after the first i steps (0 = as opened).
            std::string label;
            if (i == 0)
                label = h.dropped() ? "(older steps dropped)"
                                    : "Opened " + std::filesystem::path(source_->path()).filename().string();
            else
                label = i <= done ? h.done(i - 1).label() : h.undone(i - done - 1).label();
            const bool current = i == done, undone = i > done;
            ImGui::PushID(i);
            if (undone) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
            char num[16];
            std::snprintf(num, sizeof num, "%2d  ", i);
            if (ImGui::Selectable((std::string(num) + label).c_str(), current)) go = i;
            // The row as far as it is visible in the list (a zero height when
            // scrolled out of view: nothing there to click).
            const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
            const float top = std::max(a.y, clip_top), bottom = std::min(b.y, clip_bottom);
            history_rows_.push_back({a.x, top, b.x - a.x, std::max(0.0f, bottom - top)});
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("%s\n%s", label.c_str(),
                                  undone    ? "Click: redo up to here"
                                  : current ? "The current state"
                                            : "Click: go back to here");
            if (undone) ImGui::PopStyleColor();
            // When the current step changes (a command, undo, redo) and is not
            // in view, it is scrolled to the middle: the steps to go back to
            // above it, the undone ones to redo below it. A clicked row is in
            // view and stays where it is.
            if (current && (done != shown_done_ || total != shown_total_) && (a.y < clip_top || b.y > clip_bottom))
                ImGui::SetScrollHereY(0.5f);
            ImGui::PopID();
        }
        shown_done_ = done;
        shown_total_ = total;
        if (go >= 0 && go != done) edit([go](EditSession& s) { s.go_to(go); });
    }
    ImGui::EndChild();
    ImGui::PopStyleVar();
    ImGui::PopStyleColor();
}

}  // namespace rosemotion::editor
