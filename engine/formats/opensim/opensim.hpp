// OpenSim files (docs/opensim.md): joint positions as markers in a .trc
// file for marker-based inverse kinematics, and joint angles as a .mot
// Storage file with the coordinate names of the ARMS / MoBL-ARMS wrist and
// hand model. Also the marker table the C3D writer shares.
#pragma once

#include "solve/solver.hpp"
#include "solve/track_cache.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace rosemotion {

/// Markers on a uniform time grid: frames x markers positions (mm, Leap
/// world frame: +y up, +z toward the user) with a validity flag (0: the
/// hand is missing in that frame, a gap).
struct MarkerTable {
    std::vector<std::string> labels;  ///< node names, 27 per side
    std::vector<HandType> sides;      ///< the side of each block of 27 labels
    double rate_hz = 0;
    int frames = 0;
    std::vector<Vec3> xyz;             ///< frames x labels
    std::vector<std::uint8_t> valid;   ///< frames x labels
    std::vector<std::uint8_t> filled;  ///< per frame: some hand of the frame was gap-filled
    int markers() const { return static_cast<int>(labels.size()); }
    Vec3 at(int f, int m) const {
        return xyz[static_cast<std::size_t>(f) * labels.size() + static_cast<std::size_t>(m)];
    }
    bool is_valid(int f, int m) const {
        return valid[static_cast<std::size_t>(f) * labels.size() + static_cast<std::size_t>(m)] != 0;
    }
};

/// The 27 nodes (docs/skeleton.md 3) of each side in `sides` as markers
/// named after the nodes ("RightHandIndex2", ...), for every source frame of
/// a uniform store (rate_hz: its rate) and its cache. An arm-less elbow is
/// the estimate held from the side's first row (docs/skeleton.md 6.1).
MarkerTable marker_table(const FrameStore& store, const TrackCache& cache, const std::vector<HandType>& sides,
                         double rate_hz);

/// The .trc text (docs/opensim.md 2): PathFileType 4 header, DataRate =
/// CameraRate = OrigDataRate = rate, units mm, frames numbered from 1 with
/// time (frame - 1) / rate, TAB-separated; a missing marker's fields empty.
/// `file_name` goes into line 1. Throws std::invalid_argument without frames.
std::string format_trc(const MarkerTable& table, const std::string& file_name);
void write_trc(const std::string& path, const MarkerTable& table);

/// One coordinate of the OpenSim model and where its value comes from.
struct MotCoordinate {
    const char* name;  ///< the model's coordinate name
    int node;          ///< 27-node id
    int axis;          ///< 0 X, 1 Y, 2 Z of the node's angles
    double sign;       ///< value = sign * angle
    bool exact;        ///< false: an approximation (docs/opensim.md 3.2)
};
/// The mapping of docs/opensim.md 3 (wrist, thumb, four fingers, forearm roll).
const std::vector<MotCoordinate>& mot_coordinates();

/// The .mot text (docs/opensim.md 3): "Coordinates", version=1, nRows,
/// nColumns (time included), inDegrees=yes, endheader, then `time` and the
/// coordinates TAB-separated, one row per solved frame. Time = source frame
/// / rate when rate_hz > 0 (a uniform store), else the solve's times.
/// `filled` (optional, per solved frame) is not a column: OpenSim readers
/// want coordinates only; the header notes how many rows were filled.
std::string format_mot(const SolveResult& result, double rate_hz, int filled_rows);
void write_mot(const std::string& path, const SolveResult& result, double rate_hz, int filled_rows);

}  // namespace rosemotion
