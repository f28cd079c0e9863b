// The AnyBody panel's widgets and its plot on the timeline's time axis
// (anybody_panel.hpp).
#include "editor/anybody_panel.hpp"

#include "editor/theme.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace rosemotion::editor {

namespace {

void field(const char* label, const char* id, char* buf, std::size_t n, std::string& value, const char* tip) {
    if (std::string(buf) != value && !ImGui::IsAnyItemActive()) std::snprintf(buf, n, "%s", value.c_str());
    ImGui::TextDisabled("%s", label);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText(id, buf, n)) value = buf;
    if (tip && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
}

const ImU32 kColours[] = {palette::rgba(255, 120, 90), palette::rgba(120, 200, 255), palette::rgba(240, 210, 90),
                          palette::rgba(170, 130, 250)};

std::string shape_text(const std::vector<std::size_t>& shape) {
    std::string s;
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? "x" : "") + std::to_string(shape[i]);
    return s;
}

}  // namespace

void AnyBodyPanel::draw(const std::function<AnyBodyClip()>& clip) {
    section_heading("MODEL");
    field("Main file", "##abmain", main_buf_, sizeof main_buf_, form.main, "the model's main .any file");
    field("AnyBodyCon", "##abcon", con_buf_, sizeof con_buf_, form.con,
          "empty: $ROSEMOTION_ANYBODYCON, PATH, Wine prefixes (as the command line)");
    field("Operations", "##abops", ops_buf_, sizeof ops_buf_, form.ops,
          "load,initial-conditions,kinematics,inverse-dynamics,dump,save-h5,replay");
    field("nStep (a number, \"frames\", or empty)", "##abnstep", nstep_buf_, sizeof nstep_buf_, form.nstep, nullptr);
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 7);
    ImGui::InputDouble("time limit (s)", &form.timeout_s, 0, 0, "%.0f");
    form.timeout_s = std::max(0.0, form.timeout_s);
    const char* refs[] = {"first frame", "AnyBody horizontal", "AnyBody vertical"};
    int ref = static_cast<int>(form.reference);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::Combo("##abref", &ref, refs, 3)) form.reference = static_cast<ReferenceMode>(ref);

    section_heading("RUN");
    if (running()) {
        if (ImGui::Button("Cancel", ImVec2(-1, 0))) cancel();
    } else if (ImGui::Button("Run the in/out range", ImVec2(-1, 0))) {
        run(clip());
    }
    const bool bad = state_ == AnyBodyState::Failed;
    if (!message_.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, bad ? ImVec4(0.92f, 0.35f, 0.35f, 1) : ImVec4(0.80f, 0.83f, 0.87f, 1));
        ImGui::TextWrapped("%s", message_.c_str());
        ImGui::PopStyleColor();
    }
    if (state_ == AnyBodyState::NoAnyBodyCon) {
        ImGui::TextWrapped("%s", command_.c_str());
        if (ImGui::SmallButton("Copy the command")) ImGui::SetClipboardText(command_.c_str());
    }
    for (const std::string& e : errors_) ImGui::TextColored(ImVec4(0.92f, 0.35f, 0.35f, 1), "%s", e.c_str());
    const std::vector<std::string> lines = log_lines();
    ImGui::BeginChild("##ablog", ImVec2(0, ImGui::GetFontSize() * 8), true, ImGuiWindowFlags_HorizontalScrollbar);
    for (const std::string& l : lines) {
        const bool err = l.rfind("ERROR", 0) == 0;
        if (err) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.92f, 0.35f, 0.35f, 1));
        ImGui::TextUnformatted(l.c_str());
        if (err) ImGui::PopStyleColor();
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 4) ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();

    section_heading("RESULTS");
    if (!results_) {
        ImGui::TextDisabled("none yet");
        return;
    }
    ImGui::BeginChild("##abseries", ImVec2(0, ImGui::GetFontSize() * 9), true);
    for (const ResultsFile::Item& it : items_) {
        const bool on = std::any_of(shown_.begin(), shown_.end(), [&](const Series& s) { return s.path == it.path; });
        std::string label = it.path + "  " + shape_text(it.shape);
        if (ImGui::Selectable(label.c_str(), on)) show_series(it.path, !on);
    }
    ImGui::EndChild();
    if (csv_buf_[0] == 0)
        std::snprintf(csv_buf_, sizeof csv_buf_, "%s",
                      (std::filesystem::path(form.main).parent_path() / "results.csv").string().c_str());
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - ImGui::GetFontSize() * 6);
    ImGui::InputText("##abcsv", csv_buf_, sizeof csv_buf_);
    ImGui::SameLine();
    if (ImGui::Button("Save CSV", ImVec2(-1, 0))) export_csv(csv_buf_);
}

// The shown series' columns against the timeline's time (step k at the
// time of frame k sent), min..max of the visible steps on the y axis.
void AnyBodyPanel::draw_plot(const LayoutRects::Rect& r, const TimelineGeometry& g) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    plot_ = {g.x0, r.y + 4, g.x1 - g.x0, r.h - 8};
    const float y0 = plot_.y, h = plot_.h;
    dl->AddRectFilled(ImVec2(g.x0, y0), ImVec2(g.x1, y0 + h), palette::kTrack, 4);
    double lo = 1e300, hi = -1e300;
    for (const Series& s : shown_)
        for (double v : s.data) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(hi > lo)) hi = lo + 1;
    const double pad = (hi - lo) * 0.08;
    y0_ = lo - pad;
    y1_ = hi + pad;
    dl->PushClipRect(ImVec2(g.x0, y0), ImVec2(g.x1, y0 + h), true);
    int colour = 0;
    for (const Series& s : shown_) {
        const std::size_t rows = s.rows(), cols = std::max<std::size_t>(1, s.columns());
        for (std::size_t c = 0; c < cols && c < 12; ++c) {
            std::vector<ImVec2> pts;
            for (std::size_t k = 0; k < rows; ++k) {
                const double v = s.data[k * cols + c];
                pts.emplace_back(g.x_of(step_time(k, rows)), y0 + h - static_cast<float>((v - y0_) / (y1_ - y0_)) * h);
            }
            dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), kColours[colour++ % 4], 0, 1.5f);
        }
    }
    dl->PopClipRect();
    char range[96];
    std::snprintf(range, sizeof range, "%.4g .. %.4g", y0_, y1_);
    dl->AddText(ImVec2(g.x1 - ImGui::CalcTextSize(range).x - 6, y0 + 3), palette::kTextDim, range);
    float ty = y0 + 3;
    colour = 0;
    for (const Series& s : shown_) {
        std::string name = s.path;
        if (const std::size_t dot = name.rfind('.'); dot != std::string::npos && dot > 0) {
            const std::size_t prev = name.rfind('.', dot - 1);
            name = name.substr(prev == std::string::npos ? 0 : prev + 1);
        }
        dl->AddText(ImVec2(g.x0 + 6, ty), kColours[colour % 4], name.c_str());
        colour += static_cast<int>(std::min<std::size_t>(12, std::max<std::size_t>(1, s.columns())));
        ty += ImGui::GetFontSize();
    }
}

}  // namespace rosemotion::editor
