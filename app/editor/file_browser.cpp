#include "editor/file_browser.hpp"

#include "editor/theme.hpp"

#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace rosemotion::editor {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTitle = "Open a recording, take, BVH or edit";

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string home_dir() {
    const char* h = std::getenv("HOME");
    return h && *h ? std::string(h) : std::string("/");
}

}  // namespace

const std::vector<FileFilter>& file_filters() {
    static const std::vector<FileFilter> filters = {
        {"All the editor opens", {".json", ".json.lz", ".jsonl", ".take", ".bvh", ".rmedit"}},
        {"Leap recordings", {".json", ".json.lz", ".jsonl"}},
        {"Takes", {".take"}},
        {"BVH motion", {".bvh"}},
        {"Edits", {".rmedit"}},
        {"All files", {}},
    };
    return filters;
}

bool filter_accepts(const FileFilter& filter, const std::string& name) {
    if (filter.endings.empty()) return true;
    const std::string n = lower(name);
    for (const std::string& e : filter.endings)
        if (n.size() > e.size() && n.compare(n.size() - e.size(), e.size(), e) == 0) return true;
    return false;
}

void FileBrowser::open(const std::string& dir, std::vector<Place> places) {
    places_ = std::move(places);
    open_ = opened_now_ = true;
    selected_ = -1;
    std::error_code ec;
    fs::path d = dir.empty() ? fs::path(home_dir()) : fs::path(dir);
    if (!fs::is_directory(d, ec)) d = d.parent_path();
    if (d.empty() || !fs::is_directory(d, ec)) d = home_dir();
    navigate(d.string());
}

void FileBrowser::set_filter(int i) {
    filter_ = std::clamp(i, 0, static_cast<int>(file_filters().size()) - 1);
    if (!dir_.empty()) navigate(dir_);
}

bool FileBrowser::navigate(const std::string& where) {
    std::error_code ec;
    fs::path d = fs::path(where);
    if (d.is_relative() && !dir_.empty()) d = fs::path(dir_) / d;
    d = fs::weakly_canonical(d, ec);
    if (ec) d = fs::path(where);
    std::vector<Entry> folders, files;
    fs::directory_iterator it(d, fs::directory_options::skip_permission_denied, ec);
    if (ec) {
        message_ = "cannot list " + d.string() + ": " + ec.message();
        return false;
    }
    const FileFilter& f = file_filters()[static_cast<std::size_t>(filter_)];
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec) break;
        const std::string name = it->path().filename().string();
        if (name.empty() || name[0] == '.') continue;  // hidden entries
        std::error_code e2;
        if (it->is_directory(e2))
            folders.push_back({name, true});
        else if (filter_accepts(f, name))
            files.push_back({name, false});
    }
    auto by_name = [](const Entry& a, const Entry& b) { return lower(a.name) < lower(b.name); };
    std::sort(folders.begin(), folders.end(), by_name);
    std::sort(files.begin(), files.end(), by_name);
    entries_ = std::move(folders);
    entries_.insert(entries_.end(), files.begin(), files.end());
    dir_ = d.string();
    message_.clear();
    selected_ = -1;
    std::snprintf(typed_, sizeof typed_, "%s", (d / "").string().c_str());
    return true;
}

// Enter in the path field: a folder is entered, a file is chosen, anything
// else is named in the message line.
std::string FileBrowser::accept_typed() {
    std::error_code ec;
    fs::path p = fs::path(typed_);
    if (p.is_relative()) p = fs::path(dir_) / p;
    if (fs::is_directory(p, ec)) {
        navigate(p.string());
        refocus_ = true;  // Enter left the field: back into it for the next path
        return {};
    }
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
    message_ = "no such file or folder: " + p.string();
    refocus_ = true;
    return {};
}

void FileBrowser::draw_places() {
    ImGui::TextDisabled("PLACES");
    for (std::size_t i = 0; i < places_.size(); ++i) {
        ImGui::PushID(static_cast<int>(i));
        if (ImGui::Selectable(places_[i].label.c_str(), places_[i].path == dir_)) navigate(places_[i].path);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", places_[i].path.c_str());
        ImGui::PopID();
    }
}

std::string FileBrowser::draw_list() {
    std::string chosen;
    rects_.assign(entries_.size(), Rect{});
    if (ImGui::Selectable("..  (up one folder)", false, ImGuiSelectableFlags_AllowDoubleClick)) {
        const fs::path up = fs::path(dir_).parent_path();
        if (!up.empty()) navigate(up.string());
        return {};
    }
    const std::vector<Entry> list = entries_;  // a click may navigate (and replace entries_)
    ImGuiListClipper clip;
    clip.Begin(static_cast<int>(list.size()));
    while (clip.Step())
        for (int i = clip.DisplayStart; i < clip.DisplayEnd; ++i) {
            const Entry& e = list[static_cast<std::size_t>(i)];
            ImGui::PushID(i);
            if (e.folder) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(palette::kAccent));
            const std::string label = (e.folder ? "\xE2\x96\xB8 " : "   ") + e.name + (e.folder ? "/" : "");
            const bool clicked =
                ImGui::Selectable(label.c_str(), i == selected_, ImGuiSelectableFlags_AllowDoubleClick);
            if (e.folder) ImGui::PopStyleColor();
            const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
            if (static_cast<std::size_t>(i) < rects_.size())
                rects_[static_cast<std::size_t>(i)] = {a.x, a.y, b.x - a.x, b.y - a.y};
            ImGui::PopID();
            if (!clicked) continue;
            const std::string path = (fs::path(dir_) / e.name).string();
            if (e.folder) {  // one click enters a folder
                navigate(path);
                return {};
            }
            selected_ = i;
            std::snprintf(typed_, sizeof typed_, "%s", path.c_str());
            if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) chosen = path;
        }
    return chosen;
}

// A modal of about 70 % of the window: places | list, then path, filter, buttons.
std::string FileBrowser::draw() {
    if (!open_) return {};
    if (opened_now_) {
        ImGui::OpenPopup(kTitle);
        opened_now_ = false;
    }
    const ImGuiIO& io = ImGui::GetIO();
    const float font = ImGui::GetFontSize();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f), ImGuiCond_Always,
                            ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(
        ImVec2(std::min(io.DisplaySize.x * 0.8f, font * 56), std::min(io.DisplaySize.y * 0.8f, font * 34)));
    std::string chosen;
    bool keep = true;
    if (!ImGui::BeginPopupModal(
            kTitle, &keep, ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove)) {
        open_ = false;
        return {};
    }
    ImGui::TextDisabled("%s", dir_.c_str());
    const float bottom = ImGui::GetFrameHeightWithSpacing() * 3 + ImGui::GetStyle().ItemSpacing.y;
    const float h = std::max(font * 4, ImGui::GetContentRegionAvail().y - bottom);
    ImGui::BeginChild("##places", ImVec2(font * 12, h), true);
    draw_places();
    ImGui::EndChild();
    ImGui::SameLine();
    ImGui::BeginChild("##list", ImVec2(0, h), true);
    chosen = draw_list();
    ImGui::EndChild();
    if (!message_.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(palette::kAbsent));
        ImGui::TextUnformatted(message_.c_str());
        ImGui::PopStyleColor();
    } else {
        ImGui::TextDisabled("%zu entries", entries_.size());
    }
    ImGui::SetNextItemWidth(-font * 13);
    if (ImGui::IsWindowAppearing() || refocus_) ImGui::SetKeyboardFocusHere();
    refocus_ = false;
    if (ImGui::InputText("##path", typed_, sizeof typed_, ImGuiInputTextFlags_EnterReturnsTrue))
        chosen = accept_typed();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Type a file or folder and press Enter");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    const auto& filters = file_filters();
    auto endings = [](const FileFilter& f) {
        std::string e;
        for (const std::string& x : f.endings) e += (e.empty() ? "" : " ") + x;
        return e.empty() ? std::string("every file") : e;
    };
    if (ImGui::BeginCombo("##filter", filters[static_cast<std::size_t>(filter_)].label)) {
        for (int i = 0; i < static_cast<int>(filters.size()); ++i) {
            const FileFilter& f = filters[static_cast<std::size_t>(i)];
            if (ImGui::Selectable(f.label, i == filter_)) set_filter(i);
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", endings(f).c_str());
        }
        ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Which files the list shows: %s",
                          endings(filters[static_cast<std::size_t>(filter_)]).c_str());
    const float bw = font * 7;
    ImGui::SetCursorPosX(ImGui::GetWindowWidth() - 2 * bw - ImGui::GetStyle().ItemSpacing.x -
                         ImGui::GetStyle().WindowPadding.x);
    if (ImGui::Button("Open", ImVec2(bw, 0))) chosen = accept_typed();
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(bw, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false))
        keep = false;
    if (!chosen.empty() || !keep) {
        open_ = false;
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
    return chosen;
}

}  // namespace rosemotion::editor
