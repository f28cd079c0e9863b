#include "commands.hpp"

namespace rosemotion::app {
void add_bench_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand("bench", "Measure the solver and the BVH reader and writer");
    cmd->callback([&run] { run = [] { return 1; }; });
}
}  // namespace rosemotion::app
