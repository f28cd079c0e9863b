#include "editor/edit_command.hpp"

#include "editor/editor_app.hpp"

#include "render/image.hpp"
#include "util/error.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace rosemotion::editor {

namespace {

bool parse_size(const std::string& s, int& w, int& h) {
    auto x = s.find('x');
    if (x == std::string::npos) return false;
    try {
        std::size_t a = 0, b = 0;
        w = std::stoi(s.substr(0, x), &a);
        h = std::stoi(s.substr(x + 1), &b);
        return a == x && b == s.size() - x - 1 && w >= 320 && h >= 240 && w <= 8192 && h <= 8192;
    } catch (...) {
        return false;
    }
}

int usage(const std::string& msg) {
    print_error("%s", msg.c_str());
    return 2;
}

}  // namespace

int run_edit(const EditArgs& a) {
    HostOptions ho;
    if (!parse_size(a.size, ho.width, ho.height))
        return usage("--size " + a.size + ": expected WxH, 320x240 .. 8192x8192 (e.g. 1920x1080)");
    if (!(a.time_step_s > 0 && a.time_step_s <= 1)) return usage("--time-step: expected seconds in (0, 1]");
    if (a.frames == 0 || a.frames < -1) return usage("--frames: expected N >= 1");
    if (!a.headless && !display_available())
        return usage(
            "no display ($DISPLAY and $WAYLAND_DISPLAY are unset); run with --headless --screenshot OUT.png "
            "for a picture of the editor");
    if (!a.screenshot.empty()) {
        auto dir = std::filesystem::path(a.screenshot).parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir))
            return usage("--screenshot " + a.screenshot + ": the folder " + dir.string() + " does not exist");
    }
    std::optional<InputScript> script;
    if (!a.script.empty()) script = InputScript::load(a.script);  // InputError -> exit 2 in main
    ho.time_step_s = a.time_step_s;
    ho.fixed_step = a.fixed_step;
    const std::string file = a.file.empty() ? bundled_recording() : a.file;

    // Settings and the window layout live in config_dir(), never in the
    // working folder; headless runs (tests, batch pictures) keep none.
    EditorSettings settings;
    if (!a.headless) {
        settings.ini_path = config_dir() + "/imgui.ini";
        settings.settings_path = config_dir() + "/settings.json";
    }
    std::unique_ptr<EditorHost> host = a.headless ? make_headless_host(ho) : make_glfw_host(ho);
    EditorApp app(std::move(host), file, settings, std::move(script));
    // A bad FILE: the window opens on the bundled recording with the error in
    // front; headless there is nobody to read it, so it is bad input (exit 2).
    if (a.headless && !app.error_message().empty()) {
        print_error("%s", app.error_message().c_str());
        return 2;
    }
    // Headless without --frames: run to the script's last frame and one more
    // (a key released there is drawn released), at least 3 frames so ImGui's
    // layout has settled.
    int frames = a.frames;
    if (frames < 0 && a.headless) frames = std::max(3, app.script_last_frame() + 2);
    const bool want_shot = !a.screenshot.empty();
    app.set_capture_on_quit(want_shot);
    for (;;) {
        const bool last = frames > 0 && app.frame_index() == frames - 1;
        if (!app.frame(want_shot && last)) break;
        if (last) break;
    }
    if (want_shot) {
        if (app.last_capture().width == 0) return usage("the editor closed before a frame was drawn; no screenshot");
        render::write_png(a.screenshot, app.last_capture());
        std::printf("rosemotion edit: %s, %d frames -> %s (%dx%d)\n", app.host().description().c_str(),
                    app.frame_index(), a.screenshot.c_str(), app.last_capture().width, app.last_capture().height);
    }
    return 0;
}

void add_edit_command(CLI::App& app, app::CommandRunner& run) {
    auto* cmd = app.add_subcommand("edit",
                                   "Open the editor on a recording, take or BVH (the bundled recording without "
                                   "FILE); also headless, for screenshots and scripted sessions");
    auto a = std::make_shared<EditArgs>();
    cmd->add_option("FILE", a->file, "Leap recording (.json, .json.lz, JSON lines), take or BVH file");
    cmd->add_flag("--headless", a->headless, "no window: draw in an OSMesa context with a fixed time step");
    cmd->add_option("--size", a->size, "WxH pixels of the window or headless picture")->capture_default_str();
    cmd->add_option("--frames", a->frames, "stop after N UI frames (headless default: the script's end)");
    cmd->add_option("--screenshot", a->screenshot, "write the last frame's picture to this PNG");
    cmd->add_option("--script", a->script,
                    "play timed input events from this file (frame, mouse, down, up, click, "
                    "wheel, key, text, screenshot, quit; see app/editor/input_script.hpp)");
    cmd->add_option("--time-step", a->time_step_s, "seconds per UI frame when headless or with --fixed-step")
        ->capture_default_str();
    cmd->add_flag("--fixed-step", a->fixed_step, "window: advance by --time-step per frame instead of real time");
    cmd->callback([&run, a] { run = [a] { return run_edit(*a); }; });
}

}  // namespace rosemotion::editor
