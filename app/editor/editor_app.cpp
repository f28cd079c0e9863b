// EditorApp: set-up, the per-frame sequence and the keyboard shortcuts.
// The panels are drawn in editor_ui.cpp.
#include "editor/editor_app.hpp"

#include "editor/angle_model.hpp"
#include "editor/anybody_panel.hpp"
#include "editor/capture_panel.hpp"
#include "editor/conditioned_angles.hpp"
#include "editor/curves_panel.hpp"
#include "editor/export_panel.hpp"
#include "editor/file_browser.hpp"
#include "editor/theme.hpp"

#include "render/image.hpp"
#include "util/error.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes (io.KeysDown[] holds GLFW's in both hosts)
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace rosemotion::editor {

namespace fs = std::filesystem;

std::string bundled_recording() {
    const char* name = "pinch-57fps.json.lz";
    std::vector<fs::path> dirs;
    if (const char* env = std::getenv("ROSEMOTION_ASSETS"); env && *env) dirs.emplace_back(env);
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n > 0) {
        buf[n] = 0;
        fs::path exe_dir = fs::path(buf).parent_path();
        dirs.push_back(exe_dir / "assets");
        dirs.push_back(exe_dir / ".." / "assets");
        dirs.push_back(exe_dir / ".." / "share" / "rosemotion" / "assets");
    }
    dirs.emplace_back(ROSEMOTION_SOURCE_ASSETS);
    for (const fs::path& d : dirs)
        if (fs::exists(d / name)) return (d / name).string();
    throw std::runtime_error(std::string("cannot find the bundled recording ") + name +
                             " (looked in $ROSEMOTION_ASSETS, next to the executable and in " ROSEMOTION_SOURCE_ASSETS
                             "); give a file: rosemotion edit FILE");
}

std::string config_dir() {
    fs::path dir;
    if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x && fs::path(x).is_absolute())
        dir = x;
    else if (const char* h = std::getenv("HOME"); h && *h)
        dir = fs::path(h) / ".config";
    else
        throw std::runtime_error("neither $XDG_CONFIG_HOME nor $HOME is set: no folder for the editor's settings");
    dir /= "rosemotion";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create the settings folder " + dir.string() + ": " + ec.message());
    return dir.string();
}

EditorApp::EditorApp(std::unique_ptr<EditorHost> host, const std::string& file, const EditorSettings& settings,
                     std::optional<InputScript> script)
    : host_(std::move(host)), ini_path_(settings.ini_path), settings_path_(settings.settings_path) {
    prefs_ = load_prefs(settings_path_);
    browser_ = std::make_unique<FileBrowser>();
    curves_ = std::make_unique<CurvesPanel>();
    export_ = std::make_unique<ExportPanel>();
    conditioned_ = std::make_unique<ConditionedAngles>();
    curves_->filter_form = &export_->signal_form;  // what the curves show is what the export writes
    export_->fill_clip = [this](ExportRequest& q) { fill_export_clip(q); };
    live_capture_ = std::make_unique<CapturePanel>();
    live_capture_->folder = prefs_.capture_folder;
    anybody_panel_ = std::make_unique<AnyBodyPanel>();
    anybody_panel_->form.main = prefs_.anybody_main;
    anybody_panel_->form.con = prefs_.anybody_con;
    // A file that cannot be read opens the window anyway, on the bundled
    // recording, with the error (file and line) in front.
    if (!open_file(file)) {
        const std::string why = error_;
        if (file == bundled_recording() || !open_file(bundled_recording())) throw std::runtime_error(why);
        error_ = why;
    }
    if (!prefs_.problem.empty()) edit_message_ = prefs_.problem;
    IMGUI_CHECKVERSION();
    imgui_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(imgui_);  // CreateContext keeps another editor's context current
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = ini_path_.empty() ? nullptr : ini_path_.c_str();  // never the working folder
    io.ConfigWindowsMoveFromTitleBarOnly = true;
    apply_theme(ImGui::GetStyle());
    load_ui_font(io, ui_font_size(host_->height()));
    try {
        host_->init_imgui();
        renderer_ = std::make_unique<render::Renderer>(host_->proc_loader());
        viewport_ = std::make_unique<Viewport3D>(*renderer_, *source_);
    } catch (...) {
        viewport_.reset();
        renderer_.reset();
        host_->shutdown_imgui();
        ImGui::DestroyContext(imgui_);
        throw;
    }
    if (script) player_.emplace(std::move(*script));
}

EditorApp::~EditorApp() {
    ImGui::SetCurrentContext(imgui_);
    host_->make_current();   // another editor of the process may have drawn last (or be gone)
    live_capture_.reset();   // the live view's GL objects; an open take closes complete
    anybody_panel_.reset();  // stops a running AnyBodyCon
    viewport_.reset();       // GL objects while the context is current
    renderer_.reset();
    host_->shutdown_imgui();
    ImGui::DestroyContext(imgui_);
}

// Order within a frame: input, playback advances by the frame's time, the
// panels (the timeline may seek; the viewport then draws the frame the
// playhead shows), drawing, script screenshots, present.
bool EditorApp::frame(bool capture) {
    ImGui::SetCurrentContext(imgui_);
    if (quit_ || !host_->begin_frame()) return false;
    ImGuiIO& io = ImGui::GetIO();
    if (player_) player_->apply(frame_index_, io);
    // Files dropped onto the window open before the frame is built (no draw
    // command of this frame refers to the old take's viewport yet).
    std::vector<std::string> dropped = host_->take_dropped_paths();
    if (player_) dropped.insert(dropped.end(), player_->dropped().begin(), player_->dropped().end());
    if (!dropped.empty()) request_open(dropped.back());
    if (!open_next_.empty()) open_file(std::exchange(open_next_, {}));
    live_frame();
    if (host_->take_close_request()) request_quit();
    const double dt = host_->frame_time_s();
    sync_angles();
    ImGui::NewFrame();
    if (!scrubbing_) transport_.advance(dt, *source_);
    shortcuts();
    draw_ui(dt);
    ImGui::Render();
    // The viewport's texture changed when it was drawn in this frame.
    const long draws = viewport_->draws();
    const ImTextureID view_tex = viewport_->texture_id();
    host_->render_frame([&](ImTextureID t) { return t != view_tex || draws != shown_draws_; });
    shown_draws_ = draws;
    if (player_)
        for (const std::string& path : player_->screenshots()) {
            render::write_png(path, host_->read_frame());
            std::printf("rosemotion edit: frame %d -> %s\n", frame_index_, path.c_str());
        }
    // The last frame (Quit chosen, the script quit) is kept when asked to.
    if (capture || (capture_on_quit_ && (quit_ || (player_ && player_->quit())))) capture_ = host_->read_frame();
    host_->present();
    ++frame_index_;
    if (player_ && player_->quit()) quit_ = true;
    return !quit_;
}

bool EditorApp::edit(const std::function<void(EditSession&)>& change) {
    try {
        const int frames = source_->frames();
        change(session());
        // A key or menu edit is a step of its own (no time-window merging
        // with the next one); a drag's edits merge until its end_gesture().
        if (!gesture_) session().end_gesture();
        if (session().clip().frames() != frames) view_t1_ = -1;
        edited();
        return true;
    } catch (const std::exception& e) {  // EditError: nothing changed; a journal failure: taken back
        edited();
        edit_message_ = e.what();
        return false;
    }
}

void EditorApp::edited() {
    source_->set_session(&session());
    lanes_dirty_ = true;
    sync_angles();  // this frame's curves already show the new range
    const int last = source_->frames() - 1;
    transport_.seek_frame(std::min(transport_.frame(), last), *source_);
    if (viewport_) viewport_->edited();
    const History& h = session().history();
    if (h.done_count()) edit_message_ = h.done(h.done_count() - 1).label();
}

std::string EditorApp::edit_path_for_source() const {
    const fs::path src = fs::absolute(source_->path());
    const std::string name = src.filename().string() + ".rmedit";
    if (::access(src.parent_path().c_str(), W_OK) == 0) return (src.parent_path() / name).string();
    return (fs::path(config_dir()) / name).string();
}

// The first save writes a new edit file and replays this session's history
// into it (same commands, same marker ids), so undo keeps working after a save;
// later saves compact the journal in place.
bool EditorApp::save_edit(const std::string& path) {
    try {
        if (edit_file_ && (path.empty() || path == edit_file_->path())) {
            edit_file_->save();
        } else if (edit_file_) {
            edit_file_->save_as(path);
        } else {
            const std::string target = path.empty() ? edit_path_for_source() : path;
            auto file = EditFile::create(target, source_->path(), source_timeline_);
            EditSession& s = file->session();
            const History& h = session_->history();
            for (int i = 0; i < h.done_count(); ++i) s.replay(command_from_json(h.done(i).to_json()), false);
            for (int i = 0; i < h.undone_count(); ++i) s.replay(command_from_json(h.undone(i).to_json()), false);
            if (h.undone_count()) s.replay_undo(h.undone_count());
            if (!(s.state() == session_->state()))
                throw std::runtime_error("the replayed edit differs from the one in the window (not saved)");
            file->save();
            edit_file_ = std::move(file);
            session_.reset();
            source_->set_session(&edit_file_->session());
        }
        edit_message_ = "Saved " + edit_file_->path();
        return true;
    } catch (const std::exception& e) {
        error_ = dynamic_cast<const InputError*>(&e) ? e.what() : std::string("saving the edit: ") + e.what();
        return false;
    }
}

void EditorApp::shortcuts() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    if (!error_.empty()) {  // the error box has the keyboard
        if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false) || ImGui::IsKeyPressed(GLFW_KEY_ENTER, false)) error_.clear();
        return;
    }
    const bool ctrl = io.KeyCtrl;
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) transport_.toggle_playing(*source_);
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) transport_.step(-1, *source_);
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) transport_.step(+1, *source_);
    if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) transport_.seek_frame(0, *source_);
    if (ImGui::IsKeyPressed(GLFW_KEY_END, false)) transport_.seek_frame(source_->frames() - 1, *source_);
    if (!ctrl) {
        if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) viewport_->apply_preset(render::ViewPreset::Front);
        if (ImGui::IsKeyPressed(GLFW_KEY_2, false)) viewport_->apply_preset(render::ViewPreset::Side);
        if (ImGui::IsKeyPressed(GLFW_KEY_3, false)) viewport_->apply_preset(render::ViewPreset::Top);
        if (ImGui::IsKeyPressed(GLFW_KEY_4, false)) viewport_->apply_preset(render::ViewPreset::Sensor);
        if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) viewport_->frame_figures(transport_.frame());
        if (ImGui::IsKeyPressed(GLFW_KEY_G, false)) viewport_->options().grid = !viewport_->options().grid;
        if (ImGui::IsKeyPressed(GLFW_KEY_C, false)) {
            curves_shown_ = !curves_shown_;
            curves_chosen_ = true;
        }
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_F1, false) || ImGui::IsKeyPressed(GLFW_KEY_SLASH, false)) help_open_ = !help_open_;
    if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) help_open_ = false;
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) request_quit();
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) open_browser();
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_E, false)) export_->open = true;
    live_shortcuts();
    edit_shortcuts();
}

}  // namespace rosemotion::editor
