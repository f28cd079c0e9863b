// BVH reading (any dialect) and writing (the subset every reader accepts,
// docs/formats.md 1.6).
#pragma once

#include "rosemotion/motion.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace rosemotion {

struct BvhReadResult {
    Motion motion;
    std::vector<std::string> warnings;  ///< "file:line: ..." for tolerated quirks
};

/// Parses BVH text. `file` names the source in errors and warnings.
/// Accepts: UTF-8 BOM, CR/LF/CRLF, tabs, lower-case keywords, "End site",
/// names with colons, any channel order and count, scientific notation,
/// `Frames:` disagreeing with the data (warns, uses what is there), junk
/// after the last frame (warns). End sites become joints with end_site=true
/// named "<parent>_Nub" unless the parent already names one.
/// Throws InputError "file:line:column: expected ..." on malformed input.
BvhReadResult parse_bvh(std::string_view text, const std::string& file);
BvhReadResult read_bvh(const std::string& path);

struct BvhWriteOptions {
    int decimals = 6;  ///< fixed decimals for motion values and offsets
};

/// Serialises a motion. Every joint is written with its channels as given;
/// joints flagged end_site become "End Site" blocks.
std::string format_bvh(const Motion& motion, const BvhWriteOptions& options = {});
/// Atomic write (temporary file + rename).
void write_bvh(const std::string& path, const Motion& motion, const BvhWriteOptions& options = {});

}  // namespace rosemotion
