// Shared helpers for the test executables.
#pragma once

#include <string>
#include <vector>

namespace testutil {

/// Path inside tests/data.
std::string data(const std::string& rel);
/// A fresh empty directory under the build tree for this test.
std::string scratch_dir(const std::string& name);
/// Path of the built rosemotion executable.
std::string exe();

struct RunResult {
    int exit_code = -1;
    std::string out, err;
};
/// Runs a program with an argument vector (no shell), capturing output.
RunResult run(const std::vector<std::string>& argv);

std::vector<std::string> list_dir(const std::string& dir, const std::string& suffix = "");

}  // namespace testutil
