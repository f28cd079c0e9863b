// `rosemotion edit [FILE]`: opens the editor in a window, or headless
// (OSMesa) for screenshots and scripted sessions.
#pragma once

#include "commands.hpp"

#include <string>

namespace rosemotion::editor {

struct EditArgs {
    std::string file;  ///< empty: the bundled recording
    bool headless = false;
    std::string size = "1280x720";
    int frames = -1;         ///< stop after N frames (-1: window: never; headless: the script's end)
    std::string screenshot;  ///< PNG of the last frame
    std::string script;      ///< input script (input_script.hpp)
    double time_step_s = 1.0 / 60;
    bool fixed_step = false;  ///< window: fixed time step as headless
};

/// Runs the editor; returns the exit code (2 bad usage or input, with a
/// message on stderr). Throws for other failures (no OSMesa, no window).
int run_edit(const EditArgs& args);

/// Registers `edit`.
void add_edit_command(CLI::App& app, app::CommandRunner& run);
/// Registers `bench editor` under `bench` (editor_bench.cpp).
void add_bench_editor_command(CLI::App& bench, app::CommandRunner& run);

}  // namespace rosemotion::editor
