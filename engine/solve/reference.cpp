// Reference poses: the AnyBody neutral pose files and the reference bases of
// a track (docs/skeleton.md 4.1).
#include "solve/reference.hpp"
#include "solve/solver.hpp"

#include "util/error.hpp"
#include "util/io_util.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace rosemotion {

namespace {

std::string exe_dir() {
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return {};
    buf[n] = 0;
    return std::filesystem::path(buf).parent_path().string();
}

std::string find_asset(const std::string& file) {
    std::vector<std::string> dirs;
    if (const char* env = std::getenv("ROSEMOTION_ASSETS")) dirs.push_back(env);
    std::string ed = exe_dir();
    if (!ed.empty()) {
        dirs.push_back(ed + "/assets");
        dirs.push_back(ed + "/../assets");
        dirs.push_back(ed + "/../share/rosemotion/assets");
    }
    dirs.push_back(ROSEMOTION_SOURCE_ASSETS);
    for (auto& d : dirs) {
        std::string p = d + "/" + file;
        if (std::filesystem::exists(p)) return p;
    }
    throw std::runtime_error("cannot find the asset " + file +
                             " (looked in $ROSEMOTION_ASSETS, next to the "
                             "executable and in " ROSEMOTION_SOURCE_ASSETS ")");
}

}  // namespace

const char* to_string(ReferenceMode m) {
    switch (m) {
        case ReferenceMode::FirstFrame:
            return "first-frame";
        case ReferenceMode::AnyBodyHorizontal:
            return "anybody-horizontal";
        case ReferenceMode::AnyBodyVertical:
            return "anybody-vertical";
    }
    return "?";
}

std::optional<ReferenceMode> parse_reference_mode(const std::string& s) {
    if (s == "first-frame") return ReferenceMode::FirstFrame;
    if (s == "anybody-horizontal" || s == "anybody") return ReferenceMode::AnyBodyHorizontal;
    if (s == "anybody-vertical") return ReferenceMode::AnyBodyVertical;
    return std::nullopt;
}

NeutralPose parse_neutral_pose(const std::string& text, const std::string& file) {
    using json = nlohmann::json;
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
        throw InputError(file, std::string("invalid JSON: ") + e.what());
    }
    NeutralPose pose;
    for (auto& a : pose.axes0) a = Mat3::identity();
    const auto& names = hand_node_names(HandType::Right);
    for (int n = 1; n < kHandNodes; ++n) {
        auto it = doc.find(names[static_cast<std::size_t>(n)]);
        if (it == doc.end()) throw InputError(file, "no entry for " + names[static_cast<std::size_t>(n)]);
        const auto& e = *it;
        try {
            if (e.contains("Axes0")) {
                const auto& a = e["Axes0"];
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) pose.axes0[n].m[r][c] = a.at(r).at(c).get<double>();
            }
            const auto& r0 = e.contains("r0") ? e["r0"] : e.at("r");
            pose.r0_m[n] = {r0.at(0).get<double>(), r0.at(1).get<double>(), r0.at(2).get<double>()};
            pose.present[n] = true;
        } catch (const json::exception& ex) {
            throw InputError(file, names[static_cast<std::size_t>(n)] + ": " + ex.what());
        }
    }
    return pose;
}

const NeutralPose& anybody_neutral_pose(ReferenceMode mode) {
    static std::once_flag once_h, once_v;
    static NeutralPose horizontal, vertical;
    if (mode == ReferenceMode::AnyBodyVertical) {
        std::call_once(once_v, [] {
            std::string p = find_asset("anybody_neutral_vertical.json");
            vertical = parse_neutral_pose(read_file(p), p);
        });
        return vertical;
    }
    std::call_once(once_h, [] {
        std::string p = find_asset("anybody_neutral_horizontal.json");
        horizontal = parse_neutral_pose(read_file(p), p);
    });
    return horizontal;
}

std::array<Mat3, kHandNodes> reference_bases(const HandTrack& track, ReferenceMode mode) {
    std::array<Mat3, kHandNodes> a;
    if (mode == ReferenceMode::FirstFrame) {
        a = track.bases.anchor();
        a[0] = Mat3::identity();
        return a;
    }
    static const Mat3 c_elbow{{{-1, 0, 0}, {0, -0.3, 1}, {0, 1, 0.3}}};
    static const Mat3 c_hand{{{-1, -0.2, 0}, {0.2, -0.5, 0.9}, {-0.2, 0.88, 0.5}}};
    static const Mat3 c_thumb{{{0.9497, 0.1712, -0.2624}, {-0.0351, -0.7742, -0.6320}, {-0.3113, 0.6094, -0.7292}}};
    static const Mat3 c_finger{{{0, -1, 0}, {-1, 0, 0}, {0, 0, -1}}};
    const NeutralPose& pose = anybody_neutral_pose(mode);
    for (int n = 0; n < kHandNodes; ++n) {
        int s = hand_node_source(n);
        const Mat3* c = nullptr;
        if (s == -1 || s <= -100) {
            a[n] = Mat3::identity();
            continue;
        }
        if (s == -2)
            c = &c_elbow;
        else if (s == -3)
            c = &c_hand;
        else if (s / 4 == 0)
            c = &c_thumb;
        else
            c = &c_finger;
        a[n] = *c * transpose(pose.axes0[n]);
    }
    return a;
}

}  // namespace rosemotion
