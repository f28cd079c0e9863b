#include "rosemotion/angles.hpp"

#include "rosemotion/io_util.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace rosemotion {

JointAngles angles_of(const SolveResult& r) {
    JointAngles a;
    for (auto& j : r.skeleton.joints) a.joints.push_back(j.name);
    a.times_s = r.times_s;
    a.deg = r.angles_deg;
    return a;
}

JointAngles angles_of(const Motion& m) {
    JointAngles a;
    const auto& joints = m.skeleton.joints;
    for (auto& j : joints) a.joints.push_back(j.name);
    a.times_s.resize(static_cast<std::size_t>(m.frames));
    for (int f = 0; f < m.frames; ++f) a.times_s[static_cast<std::size_t>(f)] = f * m.frame_time_s;
    a.deg.assign(static_cast<std::size_t>(m.frames) * joints.size() * 3, 0.0);
    for (int f = 0; f < m.frames; ++f) {
        const double* row = m.frame(f);
        for (std::size_t j = 0; j < joints.size(); ++j) {
            double* o = a.deg.data() + (static_cast<std::size_t>(f) * joints.size() + j) * 3;
            for (std::size_t c = 0; c < joints[j].channels.size(); ++c) {
                Channel ch = joints[j].channels[c];
                if (is_rotation(ch)) o[channel_axis(ch)] = row[joints[j].first_channel + static_cast<int>(c)];
            }
        }
    }
    return a;
}

namespace {
void append_fixed(std::string& out, double v, int decimals) {
    if (!std::isfinite(v)) throw std::invalid_argument("non-finite value in the angle table");
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    out.append(buf, res.ptr);
}
}  // namespace

std::string format_angles_csv(const JointAngles& a) {
    std::string out = "frame,time_s,joint,x_deg,y_deg,z_deg\n";
    out.reserve(out.size() + static_cast<std::size_t>(a.frames()) * a.joints.size() * 64);
    for (int f = 0; f < a.frames(); ++f) {
        std::string prefix = std::to_string(f) + ",";
        append_fixed(prefix, a.times_s[static_cast<std::size_t>(f)], 6);
        prefix += ",";
        for (std::size_t j = 0; j < a.joints.size(); ++j) {
            out += prefix;
            out += a.joints[j];
            const double* v = a.at(f, static_cast<int>(j));
            for (int k = 0; k < 3; ++k) {
                out += ',';
                append_fixed(out, v[k], 9);
            }
            out += '\n';
        }
    }
    return out;
}

void write_angles_csv(const std::string& path, const JointAngles& angles) {
    write_file_atomic(path, format_angles_csv(angles));
}

}  // namespace rosemotion
