// The rosemotion subcommands. Each returns the process exit code:
// 0 done, 2 bad usage or bad input, 1 any other failure.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace rosemotion::app {

/// Registers a subcommand; `run` is called when it was chosen.
using CommandRunner = std::function<int()>;
void add_info_command(CLI::App& app, CommandRunner& run);
void add_convert_command(CLI::App& app, CommandRunner& run);
void add_bench_command(CLI::App& app, CommandRunner& run);
void add_render_command(CLI::App& app, CommandRunner& run);
void add_record_command(CLI::App& app, CommandRunner& run);
void add_devices_command(CLI::App& app, CommandRunner& run);
/// `bench capture`, a subcommand of `bench`.
void add_bench_capture_command(CLI::App& bench, CommandRunner& run);
/// `bench edit`, a subcommand of `bench` (cmd_bench_edit.cpp).
void add_bench_edit_command(CLI::App& bench, CommandRunner& run);
CLI::App* add_anybody_command(CLI::App& app, CommandRunner& run);  ///< the `anybody` group (cut, ...)
/// `compare` (cmd_compare.cpp) and `report` (cmd_report.cpp): docs/report.md.
void add_compare_command(CLI::App& app, CommandRunner& run);
void add_report_command(CLI::App& app, CommandRunner& run);
/// `bench report`, a subcommand of `bench` (cmd_report.cpp).
void add_bench_report_command(CLI::App& bench, CommandRunner& run);

/// Parses "A:B" (1-based, inclusive; either side may be empty).
bool parse_range(const std::string& s, int& first, int& last);

}  // namespace rosemotion::app
