// rosemotion: hand motion capture for musculoskeletal simulation.
// Thin entry point: wires the subcommands and maps errors to exit codes.
#include "commands.hpp"
#include "editor/edit_command.hpp"
#include "editor/editor_host.hpp"

#include "util/error.hpp"

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
    CLI::App app{"rosemotion " ROSEMOTION_VERSION
                 " - capture hand motion, compute joint angles, convert to BVH, CSV, glTF and AnyBody"};
    // `rosemotion` alone on a display opens the editor on the bundled recording.
    const bool open_editor = argc == 1 && rosemotion::editor::display_available();
    if (!open_editor) app.require_subcommand(1);
    // Usage errors take the one error form of every failure (docs/README.md 2).
    app.failure_message([](const CLI::App*, const CLI::Error& e) {
        return std::string("rosemotion: error: ") + e.what() + "\nRun with --help for more information.\n";
    });
    app.set_version_flag("--version", "rosemotion " ROSEMOTION_VERSION);
    rosemotion::app::CommandRunner run;
    rosemotion::app::add_info_command(app, run);
    rosemotion::app::add_convert_command(app, run);
    rosemotion::app::add_render_command(app, run);
    rosemotion::app::add_record_command(app, run);
    rosemotion::app::add_devices_command(app, run);
    rosemotion::app::add_bench_command(app, run);
    rosemotion::app::add_anybody_command(app, run);
    rosemotion::app::add_compare_command(app, run);
    rosemotion::app::add_report_command(app, run);
    rosemotion::editor::add_edit_command(app, run);
    rosemotion::editor::add_bench_editor_command(*app.get_subcommand("bench"), run);  // `bench editor`
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    if (open_editor) run = [] { return rosemotion::editor::run_edit({}); };
    try {
        return run ? run() : 2;
    } catch (const rosemotion::InputError& e) {
        rosemotion::print_error("%s", e.what());
        return 2;
    } catch (const std::exception& e) {
        rosemotion::print_error("%s", e.what());
        return 1;
    }
}
