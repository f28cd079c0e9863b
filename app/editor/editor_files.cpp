// Files in the editor (issue 11): opening (the file browser, a drop on the
// window, the recent list, the command line), what an opened file becomes
// (a recording, take or BVH with a fresh edit, or an edit file .rmedit with
// its source), the settings file with the recent files and places, the File
// menu, "Save edit as" and the unsaved-changes prompt before opening another
// file or closing the window.
#include "editor/angle_model.hpp"
#include "editor/conditioned_angles.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"
#include "editor/file_browser.hpp"
#include "editor/theme.hpp"

#include "edit/edit_input.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <imgui.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace rosemotion::editor {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kRecentMax = 10;
constexpr const char* kUnsavedTitle = "Unsaved changes";
constexpr const char* kSaveAsTitle = "Save the edit as";

// Moves `item` to the front of `list` (at most kRecentMax entries).
void remember(std::vector<std::string>& list, const std::string& item) {
    list.erase(std::remove(list.begin(), list.end(), item), list.end());
    list.insert(list.begin(), item);
    if (list.size() > kRecentMax) list.resize(kRecentMax);
}

std::vector<std::string> string_list(const nlohmann::json& j, const char* key) {
    std::vector<std::string> out;
    if (j.contains(key) && j[key].is_array())
        for (const auto& v : j[key])
            if (v.is_string()) out.push_back(v.get<std::string>());
    if (out.size() > kRecentMax) out.resize(kRecentMax);
    return out;
}

}  // namespace

// ---- settings ---------------------------------------------------------------

EditorPrefs load_prefs(const std::string& path) {
    EditorPrefs p;
    std::error_code ec;
    if (path.empty() || !fs::exists(path, ec)) return p;
    try {
        const nlohmann::json j = nlohmann::json::parse(read_file(path));
        p.recent_files = string_list(j, "recent_files");
        p.recent_places = string_list(j, "recent_places");
        p.capture_folder = j.value("capture_folder", std::string());
        p.anybody_main = j.value("anybody_main", std::string());
        p.anybody_con = j.value("anybody_con", std::string());
    } catch (const std::exception& e) {
        p.problem = path + ": " + e.what() + " (the settings start afresh)";
    }
    return p;
}

void save_prefs(const std::string& path, const EditorPrefs& p) {
    if (path.empty()) return;
    const nlohmann::json j = {{"format", "rosemotion-editor-settings"},
                              {"version", 1},
                              {"recent_files", p.recent_files},
                              {"recent_places", p.recent_places},
                              {"capture_folder", p.capture_folder},
                              {"anybody_main", p.anybody_main},
                              {"anybody_con", p.anybody_con}};
    write_file_atomic(path, j.dump(2) + "\n");
}

// ---- opening ----------------------------------------------------------------

// Everything that can fail, done before anything of the open file is replaced.
EditorApp::Loaded EditorApp::load(const std::string& path) {
    Loaded l;
    if (file_is_edit(path)) {
        std::shared_ptr<const MotionSourceTimeline> timeline;
        l.edit = EditFile::open(path, [&](const std::string& source) {
            l.file = open_motion_source(source);
            timeline = std::make_shared<const MotionSourceTimeline>(*l.file);
            return timeline;
        });
        l.timeline = timeline;
        l.angles = std::make_shared<AngleModel>(l.file->path(), l.file->store());
    } else {
        l.file = open_motion_source(path);
        l.timeline = std::make_shared<const MotionSourceTimeline>(*l.file);
        l.angles = std::make_shared<AngleModel>(path, l.file->store());
    }
    return l;
}

// Swaps a loaded file in (nothing here throws but a failing viewport).
void EditorApp::install(Loaded l) {
    std::optional<ViewOptions> options;
    if (viewport_) options = viewport_->options();
    viewport_.reset();  // it refers to the old source: first
    if (l.edit) {
        auto source = std::make_unique<ClipSource>(std::move(l.file), &l.edit->session());
        source_ = std::move(source);
        session_.reset();
        edit_file_ = std::move(l.edit);
        source_timeline_ = std::move(l.timeline);
        edit_message_ =
            edit_file_->warnings().empty() ? "Opened the edit " + edit_file_->path() : edit_file_->warnings().front();
        drag_marker_ = popup_marker_ = -1;
    } else {
        auto session = std::make_unique<EditSession>(l.timeline);
        source_ = std::make_unique<ClipSource>(std::move(l.file), session.get());
        edit_file_.reset();
        session_ = std::move(session);
        source_timeline_ = std::move(l.timeline);
        edit_message_.clear();
        drag_marker_ = popup_marker_ = -1;
    }
    if (angles_) l.angles->set_anybody_values(angles_->anybody_values());
    // The curves' hand: an edit's own setting (as convert of the edit
    // solves), else the one chosen so far when the new file holds it, else
    // the one it holds (a take of the left hand alone opens on it).
    if (l.angles && l.angles->available()) {
        const TrackCache& cache = *l.angles->cache();
        HandType hand = angles_ ? angles_->options().hand : HandType::Right;
        if (edit_file_) {
            hand = edit_file_->session().state().settings.hand;
            l.angles->preset_reference(edit_file_->session().state().settings.reference);
        }
        if (cache.rows(hand) == 0) hand = hand == HandType::Right ? HandType::Left : HandType::Right;
        if (cache.rows(hand) > 0) l.angles->preset_hand(hand);
    }
    angles_ = std::move(l.angles);
    if (!curves_chosen_) curves_shown_ = angles_ && angles_->available();
    angles_key_ = {};
    conditioned_->clear();
    condition_key_ = {};
    sync_angles();
    transport_ = Transport{};
    view_t1_ = -1;
    lanes_dirty_ = true;
    {
        const MotionSource& f = source_->file();
        file_time_s_.resize(static_cast<std::size_t>(f.frames()));
        file_confidence_.resize(static_cast<std::size_t>(f.frames()));
        for (int i = 0; i < f.frames(); ++i) {
            file_time_s_[static_cast<std::size_t>(i)] = f.time_s(i);
            // Negative: no hand in the frame (the presence lane).
            file_confidence_[static_cast<std::size_t>(i)] =
                f.hands_in_frame(i) > 0 ? static_cast<float>(f.confidence(i)) : -1.0f;
        }
    }
    {
        const fs::path src = fs::absolute(source_->path());
        std::string stem = src.filename().string();
        for (const char* ext : {".json.lz", ".jsonl", ".json", ".take", ".bvh"})
            if (stem.size() > std::char_traits<char>::length(ext) &&
                stem.compare(stem.size() - std::char_traits<char>::length(ext), std::string::npos, ext) == 0) {
                stem.resize(stem.size() - std::char_traits<char>::length(ext));
                break;
            }
        export_->set_default_base((src.parent_path() / stem).string());
    }
    // As convert without --hand: both hands where the file holds two and
    // the format holds both (the panel's Hand: Both).
    // (An edit has a hand of its own, which convert of it writes.)
    export_->form.both_hands = !edit_file_ && angles_ && angles_->available() &&
                               angles_->cache()->rows(HandType::Right) > 0 &&
                               angles_->cache()->rows(HandType::Left) > 0;
    if (angles_) {  // one hand: the curves' hand and reference
        export_->form.options.hand = angles_->options().hand;
        export_->form.options.reference = angles_->options().reference;
    }
    if (renderer_) {
        viewport_ = std::make_unique<Viewport3D>(*renderer_, *source_);
        if (options) viewport_->options() = *options;
    }
}

bool EditorApp::open_file(const std::string& path) {
    try {
        install(load(path));
        error_.clear();
        const std::string shown = edit_file_ ? edit_file_->path() : path;
        remember(prefs_.recent_files, fs::absolute(shown).lexically_normal().string());
        remember(prefs_.recent_places, fs::absolute(shown).parent_path().lexically_normal().string());
        store_prefs();
        return true;
    } catch (const std::exception& e) {
        // InputError says "file:line: message"; others name the file here.
        error_ = dynamic_cast<const InputError*>(&e) ? e.what() : path + ": " + e.what();
        return false;
    }
}

void EditorApp::store_prefs() {
    try {
        save_prefs(settings_path_, prefs_);
    } catch (const std::exception& e) {
        edit_message_ = std::string("settings not saved: ") + e.what();
    }
}

// The clip's lanes from the file's per-frame arrays: each segment's frames
// keep their recorded intervals, starting at the segment's clip time
// (ClipSource::time_s), in one pass.
const TimelineLanes& EditorApp::lanes() {
    if (lanes_dirty_) build_lanes(*lanes_);
    lanes_dirty_ = false;
    return *lanes_;
}

void EditorApp::build_lanes(TimelineLanes& lanes) const {
    TimelineLanes* l = &lanes;
    const Clip& c = source_->clip();
    const std::size_t n = static_cast<std::size_t>(c.frames());
    l->time_s.resize(n);
    l->confidence.resize(n);
    l->run_starts.clear();
    l->run_present.clear();
    std::size_t p = 0, tracked = 0;
    for (int i = 0; i < static_cast<int>(c.segments().size()); ++i) {
        const Segment& seg = c.segments()[static_cast<std::size_t>(i)];
        const double t0 = source_->time_s(c.segment_start(i)) - file_time_s_[static_cast<std::size_t>(seg.first)];
        for (int f = seg.first; f <= seg.last; ++f, ++p) {
            const float conf = file_confidence_[static_cast<std::size_t>(f)];
            const bool present = conf >= 0;
            l->time_s[p] = t0 + file_time_s_[static_cast<std::size_t>(f)];
            l->confidence[p] = present ? conf : 0.0f;
            tracked += present;
            if (p == 0 || present != (l->run_present.back() != 0)) {
                l->run_starts.push_back(static_cast<int>(p));
                l->run_present.push_back(present ? 1 : 0);
            }
        }
    }
    l->tracked_percent = n ? 100.0 * static_cast<double>(tracked) / static_cast<double>(n) : 0.0;
}

// ---- asking before unsaved changes are lost ------------------------------------

void EditorApp::request_open(const std::string& path) {
    if (session().modified()) {
        pending_ = Pending::Open;
        pending_path_ = path;
        return;
    }
    open_next_ = path;  // at the start of the next frame, before anything refers to the old file
}

void EditorApp::request_quit() {
    if (session().modified()) {
        pending_ = Pending::Quit;
        return;
    }
    quit_ = true;
}

void EditorApp::resolve_pending(bool proceed) {
    const Pending p = pending_;
    pending_ = Pending::None;
    if (!proceed) return;
    if (p == Pending::Quit) quit_ = true;
    if (p == Pending::Open) open_next_ = pending_path_;
}

// Save / Don't save / Cancel. Save that fails keeps the prompt's action undone
// (the error box says why).
void EditorApp::draw_unsaved_prompt() {
    if (pending_ == Pending::None) return;
    if (!ImGui::IsPopupOpen(kUnsavedTitle)) ImGui::OpenPopup(kUnsavedTitle);
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.4f), ImGuiCond_Always,
                            ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(io.DisplaySize.x * 0.6f, ImGui::GetFontSize() * 32), 0));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(20, 16));
    if (ImGui::BeginPopupModal(
            kUnsavedTitle, nullptr,
            ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoResize)) {
        const std::string name = fs::path(source_->path()).filename().string();
        ImGui::TextWrapped("The edit of %s has changes that are not saved.", name.c_str());
        ImGui::TextDisabled(
            "%s", pending_ == Pending::Quit ? "Save them before closing?" : "Save them before opening another file?");
        ImGui::Dummy(ImVec2(0, 6));
        const float bw = ImGui::GetFontSize() * 7;
        int choice = -1;  // 0 save, 1 discard, 2 cancel
        const char* labels[] = {"Save", "Don't save", "Cancel"};
        const std::string target = edit_path().empty() ? edit_path_for_source() : edit_path();
        const std::string tips[] = {"Save the edit to " + target + ", then go on", "Lose the changes and go on",
                                    "Keep this file open"};
        for (int i = 0; i < 3; ++i) {
            if (i) ImGui::SameLine();
            if (ImGui::Button(labels[i], ImVec2(bw, 0))) choice = i;
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tips[i].c_str());
            const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
            prompt_buttons_[static_cast<std::size_t>(i)] = {a.x, a.y, b.x - a.x, b.y - a.y};
        }
        if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) choice = 2;
        if (choice >= 0) {
            ImGui::CloseCurrentPopup();
            if (choice == 0)
                resolve_pending(save_edit());
            else
                resolve_pending(choice == 1);
        }
        ImGui::EndPopup();
    }
    ImGui::PopStyleVar();
}

// ---- File menu, browser, save as -------------------------------------------------

void EditorApp::open_browser() {
    std::vector<FileBrowser::Place> places;
    if (const char* h = std::getenv("HOME"); h && *h) places.push_back({"Home", h});
    places.push_back({"This file's folder", fs::absolute(source_->path()).parent_path().string()});
    try {
        places.push_back({"Bundled recordings", fs::path(bundled_recording()).parent_path().string()});
    } catch (const std::exception&) {}
    places.push_back({"Working folder", fs::current_path().string()});
    for (const std::string& p : prefs_.recent_places)
        places.push_back({fs::path(p).filename().string() + "  (recent)", p});
    browser_->open(fs::absolute(source_->path()).parent_path().string(), std::move(places));
}

void EditorApp::draw_file_menu() {
    if (!ImGui::BeginMenu("File")) return;
    if (ImGui::MenuItem("Open\xE2\x80\xA6", "Ctrl+O")) open_browser();
    if (ImGui::BeginMenu("Open recent", !prefs_.recent_files.empty())) {
        for (const std::string& f : prefs_.recent_files)
            if (ImGui::MenuItem(f.c_str())) request_open(f);
        ImGui::Separator();
        if (ImGui::MenuItem("Clear the list")) {
            prefs_.recent_files.clear();
            store_prefs();
        }
        ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Save edit", "Ctrl+S")) save_edit();
    if (ImGui::MenuItem("Save edit as\xE2\x80\xA6")) open_save_as();
    if (ImGui::MenuItem("Save in/out as a new take\xE2\x80\xA6", nullptr, false, angles_ && angles_->available()))
        open_take_export();
    if (ImGui::MenuItem("Export\xE2\x80\xA6", "Ctrl+E")) export_->open = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) request_quit();
    ImGui::EndMenu();
}

void EditorApp::open_save_as() {
    const std::string p = edit_path().empty() ? edit_path_for_source() : edit_path();
    std::snprintf(save_as_buf_, sizeof save_as_buf_, "%s", p.c_str());
    save_as_open_ = true;
}

// The export panel set to write the in/out range as a .take.
void EditorApp::open_take_export() {
    export_->form.format = ExportFormat::Take;
    export_->auto_path();
    export_->open = true;
}

void EditorApp::draw_save_as() {
    if (!save_as_open_) return;
    if (!ImGui::IsPopupOpen(kSaveAsTitle)) ImGui::OpenPopup(kSaveAsTitle);
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.4f), ImGuiCond_Always,
                            ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(io.DisplaySize.x * 0.7f, ImGui::GetFontSize() * 40), 0));
    if (ImGui::BeginPopupModal(kSaveAsTitle, &save_as_open_,
                               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings)) {
        ImGui::TextDisabled(
            "The edit file (.rmedit) keeps the cuts, in/out, markers and history; the recording is not changed.");
        ImGui::SetNextItemWidth(-1);
        if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
        bool go =
            ImGui::InputText("##save-as", save_as_buf_, sizeof save_as_buf_, ImGuiInputTextFlags_EnterReturnsTrue);
        const float bw = ImGui::GetFontSize() * 7;
        if (ImGui::Button("Save", ImVec2(bw, 0))) go = true;
        ImGui::SameLine();
        if (ImGui::Button("Cancel", ImVec2(bw, 0))) save_as_open_ = false;
        if (go) {
            std::string p = save_as_buf_;
            if (fs::path(p).extension() != ".rmedit") p += ".rmedit";
            if (save_edit(p)) save_as_open_ = false;
        }
        if (!save_as_open_) ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
}

// Drawn every frame after the panels: the browser's choice opens (asking first
// about unsaved changes), then the save-as box and the prompt.
void EditorApp::draw_file_dialogs() {
    const std::string chosen = browser_->draw();
    if (!browser_->is_open() && browse_for_ghost_) {
        browse_for_ghost_ = false;
        if (!chosen.empty()) set_ghost(chosen);
    } else if (!chosen.empty()) {
        request_open(chosen);
    }
    draw_save_as();
    draw_unsaved_prompt();
}

}  // namespace rosemotion::editor
