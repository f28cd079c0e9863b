// BVH reader/writer throughput benchmark (used by `rosemotion bench`).
#pragma once

#include <string>

namespace rosemotion {

struct BvhBenchResult {
    double mb = 0;               ///< size of the generated text, 10^6 bytes
    double read_mb_s = 0;        ///< parse_bvh of the in-memory text, best of `repeats`
    double write_mb_s = 0;       ///< format_bvh of the parsed motion (output MB / s), best of `repeats`
    int frames = 0;              ///< frames in the generated file
    double written_mb = 0;       ///< size of format_bvh's output, 10^6 bytes
    double read_file_mb_s = 0;   ///< read_bvh of the generated file (file read + parse)
    double write_file_mb_s = 0;  ///< write_bvh (format + atomic write with fsync) beside it, then removed
    int repeats = 0;
};

/// Builds a BVH text by repeating the frame lines of `corpus_walk_bvh`
/// (tests/data/corpus/bvh/pymo_walk.bvh: 72,000 frames make ~40 MB) with its
/// hierarchy and a `Frames:` line that matches, writes it to
/// `out_path_for_generated_file` (so other readers can be timed on it, e.g.
/// `assimp info`), then times parse_bvh, format_bvh, read_bvh and write_bvh
/// on it, best of `repeats` runs each (wall clock), and checks that the
/// motion read back has `frames` frames.
/// Throws InputError / std::runtime_error on unreadable input or write errors.
BvhBenchResult bench_bvh(const std::string& corpus_walk_bvh, int frames, const std::string& out_path_for_generated_file,
                         int repeats = 3);

}  // namespace rosemotion
