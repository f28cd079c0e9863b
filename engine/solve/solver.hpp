// The joint-angle solver of docs/skeleton.md 4 and docs/angles.md 2-3: hand tracks (every node's
// basis and position per accepted frame) and the angles computed from them.
#pragma once

#include "model/hand.hpp"
#include "model/hand_skeleton.hpp"
#include "model/motion.hpp"
#include "solve/reference.hpp"
#include "solve/track_cache.hpp"

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rosemotion {

struct SolveOptions {
    ReferenceMode reference = ReferenceMode::FirstFrame;
    HandType hand = HandType::Right;
    double fps = 0;       ///< frame-rate throttle (docs/angles.md 5.2); 0: every frame
    int range_first = 0;  ///< 1-based, inclusive, over accepted frames; 0: from the start
    int range_last = 0;   ///< 0: to the end
    /// Positions in the list of source frames that are solved (an edit's
    /// in/out; 0-based, inclusive; list_out < 0: to the end). Frames before
    /// list_in still count for the frame-rate throttle and for the first
    /// accepted frame (docs/angles.md 5.3), as for a cut of the whole list;
    /// the range counts accepted frames from list_in.
    int list_in = 0;
    int list_out = -1;
};

/// Picks the chosen hand from each frame (wherever it is in the hand list),
/// applies the frame-rate throttle and range, mirrors left hands, and builds
/// every node's basis and position. Throws InputError if no frame has the hand.
/// (A TrackCache of the take and select_track over all its frames.)
HandTrack extract_hand_track(const Take& take, const SolveOptions& options);

/// The track of a solve over a list of source frames of a cache, in the
/// list's order: frames without the chosen hand are skipped, then the
/// frame-rate throttle (docs/angles.md 5.2) and the range (5.3) apply over
/// the remaining frames. Throws InputError (naming the cache's source) if no
/// frame is left.
HandTrack select_track(const TrackCache& cache, std::span<const int> source_frames, const SolveOptions& options);

struct SolveResult {
    HandTrack track;
    Skeleton skeleton;               ///< 27 nodes, rest offsets in mm
    std::vector<double> angles_deg;  ///< frames x 27 x 3 (X, Y, Z rotation)
    std::vector<double> times_s;     ///< from the first accepted frame
    double fps = 0;                  ///< frame rate of the result
    int frames() const { return static_cast<int>(times_s.size()); }
    const double* angles(int f, int node) const { return angles_deg.data() + (f * kHandNodes + node) * 3; }
};

/// Reference bases A_x for the chosen mode.
std::array<Mat3, kHandNodes> reference_bases(const HandTrack& track, ReferenceMode mode);

/// The fast solver over a list of source frames of a cache (any clip, in its
/// order; select_track says which frames are kept). The result's track views
/// the cache (kept alive by it). For a 10-minute 120 Hz take: ~tens of ms.
SolveResult solve(const TrackCache& cache, std::span<const int> source_frames, const SolveOptions& options);
/// Every frame of a take: a TrackCache of it, then the solve above.
SolveResult solve(const Take& take, const SolveOptions& options);
/// 0, 1, ..., frames - 1 (every source frame, in order).
std::vector<int> all_source_frames(int frames);
/// Angle computation over an extracted track with given reference bases;
/// `threads` 2 splits a long track in two halves (same result). solve() uses
/// 2 threads where the machine has them.
void solve_angles(const HandTrack& track, const std::array<Mat3, kHandNodes>& reference,
                  std::vector<double>& angles_deg, int threads = 1);
/// The plain double implementation of docs/angles.md 2-3, node by node, kept as
/// the oracle for the fast path.
void solve_angles_reference(const HandTrack& track, const std::array<Mat3, kHandNodes>& reference,
                            std::vector<double>& angles_deg);
/// docs/angles.md 3 Cardan extraction: angles (degrees) of L = Rx(a)Ry(b)Rz(c)
/// from R = L^T, with the two-solution choice.
Vec3 cardan_xyz_from_r(const Mat3& R);

enum class BvhChannels { Rotation, Position };
/// The motion of a solve: rotation mode (root 6 channels, others 3) or
/// position mode (6 channels everywhere, OFFSET 0, positions in the parent's
/// animated frame; docs/bvh.md 4).
Motion to_motion(const SolveResult& result, BvhChannels channels);
/// to_motion in pieces, for writers that stream (no Motion of every frame):
/// the header is to_motion's motion without values (skeleton, frames, frame
/// time; in position mode the End Site offsets from frame 0), and
/// motion_rows writes `count` of its frames from `first` into `out`
/// (count x channel_count() values), exactly to_motion's values.
Motion motion_header(const SolveResult& result, BvhChannels channels);
void motion_rows(const SolveResult& result, BvhChannels channels, const Motion& header, int first, int count,
                 double* out);

}  // namespace rosemotion
