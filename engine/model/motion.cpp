#include "model/motion.hpp"

#include <cctype>

namespace rosemotion {

int joint_name_side(const std::string& name) {
    std::string base = name.substr(name.find(':') == std::string::npos ? 0 : name.find(':') + 1);
    std::string l = base;
    for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (l.find("left") != std::string::npos) return -1;
    if (l.find("right") != std::string::npos) return 1;
    // A one-letter word between separators, anywhere in the name: L_ / _L /
    // .L / l_ prefixes and suffixes and 3ds Max Biped's "Bip01 L " / "Bip01_L_".
    std::size_t start = 0;
    for (std::size_t i = 0; i <= l.size(); ++i) {
        const bool sep = i == l.size() || l[i] == '_' || l[i] == ' ' || l[i] == '.' || l[i] == '-';
        if (!sep) continue;
        if (i - start == 1 && (l[start] == 'l' || l[start] == 'r')) return l[start] == 'l' ? -1 : 1;
        start = i + 1;
    }
    // camelCase prefix: "lShldr", "LHipJoint", "rForeArm".
    if (base.size() >= 2 && std::isupper(static_cast<unsigned char>(base[1]))) {
        if (base[0] == 'l' || base[0] == 'L') return -1;
        if (base[0] == 'r' || base[0] == 'R') return 1;
    }
    return 0;
}

const char* to_string(Channel c) {
    static const char* names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    return names[static_cast<int>(c)];
}

int Skeleton::channel_count() const {
    int n = 0;
    for (auto& j : joints) n += static_cast<int>(j.channels.size());
    return n;
}

int Skeleton::find(const std::string& name) const {
    for (std::size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<int>(i);
    return -1;
}

void Skeleton::assign_channel_indices() {
    int n = 0;
    for (auto& j : joints) {
        j.first_channel = n;
        n += static_cast<int>(j.channels.size());
    }
}

void forward_kinematics(const Motion& motion, int f, std::vector<JointPose>& out) {
    const auto& joints = motion.skeleton.joints;
    out.resize(joints.size());
    const double* row = motion.frame(f);
    for (std::size_t i = 0; i < joints.size(); ++i) {
        const Joint& j = joints[i];
        Vec3 t = j.offset;
        Mat3 r = Mat3::identity();
        const double* v = row + j.first_channel;
        for (std::size_t c = 0; c < j.channels.size(); ++c) {
            Channel ch = j.channels[c];
            if (is_rotation(ch))
                r = r * rot_axis_deg(channel_axis(ch), v[c]);
            else
                t[channel_axis(ch)] = v[c];
        }
        if (j.parent < 0) {
            out[i].rotation = r;
            out[i].position = t;
        } else {
            const JointPose& p = out[static_cast<std::size_t>(j.parent)];
            out[i].rotation = p.rotation * r;
            out[i].position = p.position + p.rotation * t;
        }
    }
}

void rest_pose(const Skeleton& skeleton, std::vector<JointPose>& out) {
    out.resize(skeleton.joints.size());
    for (std::size_t i = 0; i < skeleton.joints.size(); ++i) {
        const Joint& j = skeleton.joints[i];
        if (j.parent < 0) {
            out[i] = {Mat3::identity(), j.offset};
        } else {
            const JointPose& p = out[static_cast<std::size_t>(j.parent)];
            out[i] = {p.rotation, p.position + p.rotation * j.offset};
        }
    }
}

}  // namespace rosemotion

#include "model/throttle.hpp"

#include <cmath>
#include <stdexcept>

namespace rosemotion {

Motion select_frames(const Motion& motion, double fps, int first, int last) {
    Motion out;
    out.skeleton = motion.skeleton;
    out.frame_time_s = fps > 0 ? 1.0 / fps : motion.frame_time_s;
    const std::size_t nch = static_cast<std::size_t>(motion.skeleton.channel_count());
    // Integer microsecond times, as for recordings.
    FrameThrottle throttle(fps);
    int accepted = 0;
    for (int f = 0; f < motion.frames; ++f) {
        std::int64_t t = std::llround(f * motion.frame_time_s * 1e6);
        if (!throttle.accept(t)) continue;
        ++accepted;
        if (first > 0 && accepted < first) continue;
        if (last > 0 && accepted > last) break;
        out.values.insert(out.values.end(), motion.frame(f), motion.frame(f) + nch);
        ++out.frames;
    }
    if (out.frames == 0)
        throw std::invalid_argument("the range " + std::to_string(first) + ":" + std::to_string(last) +
                                    " selects no frame (" + std::to_string(accepted) + " frames accepted)");
    return out;
}

}  // namespace rosemotion
