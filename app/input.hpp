// Loading any input the CLI accepts: Leap recordings and BVH files.
#pragma once

#include "rosemotion/bvh.hpp"
#include "rosemotion/hand.hpp"

#include <optional>
#include <string>

namespace rosemotion::app {

enum class InputKind { LeapRecording, Bvh };

struct LoadedInput {
    InputKind kind;
    std::optional<Take> take;        ///< Leap recordings
    std::optional<BvhReadResult> bvh;
};

/// Decides by extension (.bvh) or content and reads the file.
LoadedInput load_input(const std::string& path);

}  // namespace rosemotion::app
