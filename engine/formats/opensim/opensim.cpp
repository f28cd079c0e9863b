// OpenSim .trc and .mot writers (opensim.hpp; docs/opensim.md).
#include "formats/opensim/opensim.hpp"

#include "model/hand_skeleton.hpp"
#include "util/io_util.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace rosemotion {

MarkerTable marker_table(const FrameStore& store, const TrackCache& cache, const std::vector<HandType>& sides,
                         double rate_hz) {
    MarkerTable t;
    t.rate_hz = rate_hz;
    t.frames = store.frames();
    t.sides = sides;
    for (HandType s : sides)
        for (const std::string& n : hand_node_names(s)) t.labels.push_back(n);
    const std::size_t m = t.labels.size();
    t.xyz.assign(static_cast<std::size_t>(t.frames) * m, Vec3{});
    t.valid.assign(static_cast<std::size_t>(t.frames) * m, 0);
    t.filled.assign(static_cast<std::size_t>(t.frames), 0);
    for (int f = 0; f < t.frames; ++f) {
        for (std::size_t si = 0; si < sides.size(); ++si) {
            const HandType side = sides[si];
            const int row = cache.row_of(side, f);
            if (row < 0) continue;
            const int h = store.find_hand(f, side);
            if (h >= 0 && store.hand_filled(f, h)) t.filled[static_cast<std::size_t>(f)] = 1;
            const auto p = cache.world_positions(side, row, 0);
            for (int n = 0; n < kHandNodes; ++n) {
                const std::size_t at = static_cast<std::size_t>(f) * m + si * kHandNodes + static_cast<std::size_t>(n);
                t.xyz[at] = p[static_cast<std::size_t>(n)];
                t.valid[at] = 1;
            }
        }
    }
    return t;
}

namespace {

void append(std::string& s, const char* fmt, double v) {
    char b[64];
    std::snprintf(b, sizeof b, fmt, v);
    s += b;
}

}  // namespace

std::string format_trc(const MarkerTable& t, const std::string& file_name) {
    if (t.frames < 1 || t.markers() < 1) throw std::invalid_argument("no frames to write as markers");
    std::string s = "PathFileType\t4\t(X/Y/Z)\t" + file_name + "\n";
    s += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
    append(s, "%.6f\t", t.rate_hz);
    append(s, "%.6f\t", t.rate_hz);
    s += std::to_string(t.frames) + "\t" + std::to_string(t.markers()) + "\tmm\t";
    append(s, "%.6f\t", t.rate_hz);
    s += "1\t" + std::to_string(t.frames) + "\n";
    s += "Frame#\tTime";
    // Marker names are unique: with both hands each root is named after its
    // side (RightLeap_Root, LeftLeap_Root), as in the two-hand CSV.
    for (std::size_t i = 0; i < t.labels.size(); ++i) {
        const std::string& l = t.labels[i];
        const bool root = l == "Leap_Root" && t.sides.size() > 1;
        s +=
            "\t" + (root ? std::string(t.sides[i / kHandNodes] == HandType::Left ? "Left" : "Right") : "") + l + "\t\t";
    }
    s += "\n\t";
    for (int m = 1; m <= t.markers(); ++m) {
        const std::string i = std::to_string(m);
        s += "\tX" + i + "\tY" + i + "\tZ" + i;
    }
    s += "\n\n";
    for (int f = 0; f < t.frames; ++f) {
        s += std::to_string(f + 1);
        append(s, "\t%.9f", f / t.rate_hz);
        for (int m = 0; m < t.markers(); ++m) {
            if (!t.is_valid(f, m)) {
                s += "\t\t\t";
                continue;
            }
            const Vec3 p = t.at(f, m);
            append(s, "\t%.6f", p.x);
            append(s, "\t%.6f", p.y);
            append(s, "\t%.6f", p.z);
        }
        s += "\n";
    }
    return s;
}

void write_trc(const std::string& path, const MarkerTable& table) {
    write_file_atomic(path, format_trc(table, std::filesystem::path(path).filename().string()));
}

const std::vector<MotCoordinate>& mot_coordinates() {
    // docs/opensim.md 3: node ids of docs/skeleton.md 3.1. Flexion is -X (as
    // for AnyBody, docs/anyscript.md 3), abduction/deviation -Y.
    static const std::vector<MotCoordinate> c = [] {
        std::vector<MotCoordinate> v = {
            {"pro_sup", 1, 2, 1, false},      {"deviation", 2, 1, -1, false},     {"flexion", 2, 0, -1, false},
            {"cmc_flexion", 3, 0, -1, false}, {"cmc_abduction", 3, 1, -1, false}, {"mp_flexion", 4, 0, -1, false},
            {"ip_flexion", 5, 0, -1, false},
        };
        static const char* mcp_f[] = {"2mcp_flexion", "3mcp_flexion", "4mcp_flexion", "5mcp_flexion"};
        static const char* mcp_a[] = {"2mcp_abduction", "3mcp_abduction", "4mcp_abduction", "5mcp_abduction"};
        static const char* pm[] = {"2pm_flexion", "3pm_flexion", "4pm_flexion", "5pm_flexion"};
        static const char* md[] = {"2md_flexion", "3md_flexion", "4md_flexion", "5md_flexion"};
        for (int f = 0; f < 4; ++f) {
            const int mcp = 8 + 5 * f;  // proximal bone node: the MCP joint
            v.push_back({mcp_f[f], mcp, 0, -1, false});
            v.push_back({mcp_a[f], mcp, 1, -1, false});
            v.push_back({pm[f], mcp + 1, 0, -1, false});
            v.push_back({md[f], mcp + 2, 0, -1, false});
        }
        return v;
    }();
    return c;
}

std::string format_mot(const SolveResult& r, double rate_hz, int filled_rows) {
    if (r.frames() < 1) throw std::invalid_argument("no frames to write as coordinates");
    const auto& coords = mot_coordinates();
    std::string s = "Coordinates\nversion=1\nnRows=" + std::to_string(r.frames()) +
                    "\nnColumns=" + std::to_string(coords.size() + 1) + "\ninDegrees=yes\n";
    s += "\nrosemotion: joint angles mapped to the ARMS wrist and hand model (docs/opensim.md)";
    s += r.track.side == HandType::Left ? "; a left hand in the mirrored right-hand convention" : "";
    if (filled_rows > 0) s += "; " + std::to_string(filled_rows) + " rows gap-filled";
    if (r.track.carpals_estimated) s += "; metacarpal bases estimated (no carpal positions; docs/skeleton.md 6.2)";
    s += "\nendheader\ntime";
    for (const MotCoordinate& c : coords) s += std::string("\t") + c.name;
    s += "\n";
    for (int f = 0; f < r.frames(); ++f) {
        const double t = rate_hz > 0 ? r.track.source_frames[static_cast<std::size_t>(f)] / rate_hz
                                     : r.times_s[static_cast<std::size_t>(f)];
        append(s, "%.9f", t);
        for (const MotCoordinate& c : coords) append(s, "\t%.9f", c.sign * r.angles(f, c.node)[c.axis]);
        s += "\n";
    }
    return s;
}

void write_mot(const std::string& path, const SolveResult& result, double rate_hz, int filled_rows) {
    write_file_atomic(path, format_mot(result, rate_hz, filled_rows));
}

}  // namespace rosemotion
