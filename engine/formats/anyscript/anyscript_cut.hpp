// Cutting a folder of AnyBody interpolation files to a frame range.
#pragma once

#include <string>
#include <vector>

namespace rosemotion {

// ---- cutting -----------------------------------------------------------------

struct CutResult {
    int frames_before = 0;  ///< length of every vector before the cut
    int frames_after = 0;
    std::vector<std::string> files;  ///< the files rewritten
    int time_decimals = 5;
};

/// Keeps frames first..last (1-based, inclusive; 0 = open end) in every
/// vector of every interpolation file (*.any, not hidden) in `dir`, and
/// re-spaces TimeSerie from 0 to 1 over the kept frames (format_time_serie).
/// Kept values keep their exact spelling; every other item is unchanged.
/// Files without vectors (FingerLength.any) are left alone. All rewritten
/// files are replaced together or none (write_files_together).
/// Throws InputError for: no interpolation file in dir, no TimeSerie vector,
/// vectors of different lengths (names both, with locations), an AnyVector
/// whose value is not a list of numbers, a range outside 1..N or keeping
/// fewer than 2 frames, and any parse error.
CutResult cut_interpolation_dir(const std::string& dir, int first, int last);

}  // namespace rosemotion
