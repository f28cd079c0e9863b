// C3D writer (c3d.hpp; docs/c3d.md). Words are little-endian; blocks 512 bytes.
#include "formats/c3d/c3d.hpp"

#include "util/io_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace rosemotion {

namespace {

constexpr std::size_t kBlock = 512;

void put16(std::string& s, std::size_t at, std::int32_t v) {
    s[at] = static_cast<char>(v & 0xff);
    s[at + 1] = static_cast<char>((v >> 8) & 0xff);
}
void app16(std::string& s, std::int32_t v) {
    s.push_back(static_cast<char>(v & 0xff));
    s.push_back(static_cast<char>((v >> 8) & 0xff));
}
void appf(std::string& s, float f) {
    char b[4];
    std::memcpy(b, &f, 4);  // the build targets little-endian x86-64 / arm64
    s.append(b, 4);
}

// The parameter section's records.
class Params {
public:
    void group(int id, const std::string& name, const std::string& desc) {
        begin(name, -id, false);
        finish(desc);
    }
    void int16s(int group, const std::string& name, const std::vector<std::int32_t>& v, bool locked,
                const std::string& desc, bool scalar = false) {
        begin(name, group, locked);
        s_.push_back(2);
        dims(scalar ? std::vector<int>{} : std::vector<int>{static_cast<int>(v.size())});
        for (std::int32_t x : v) app16(s_, x);
        finish(desc);
    }
    void floats(int group, const std::string& name, float v, bool locked, const std::string& desc) {
        begin(name, group, locked);
        s_.push_back(4);
        dims({});
        appf(s_, v);
        finish(desc);
    }
    void chars(int group, const std::string& name, const std::vector<std::string>& v, int width,
               const std::string& desc) {
        begin(name, group, false);
        s_.push_back(static_cast<char>(-1));
        if (v.size() == 1)
            dims({width});
        else
            dims({width, static_cast<int>(v.size())});
        for (const std::string& x : v) {
            std::string t = x.substr(0, static_cast<std::size_t>(width));
            t.resize(static_cast<std::size_t>(width), ' ');
            s_ += t;
        }
        finish(desc);
    }
    /// Where a scalar int16 parameter's value sits (for DATA_START).
    std::size_t last_value_at() const { return last_value_; }
    std::string take() {
        put16(s_, offset_at_, 0);  // the last record: no next
        return std::move(s_);
    }

private:
    void begin(const std::string& name, int id, bool locked) {
        const int n = static_cast<int>(name.size());
        s_.push_back(static_cast<char>(locked ? -n : n));
        s_.push_back(static_cast<char>(id));
        s_ += name;
        offset_at_ = s_.size();
        app16(s_, 0);
    }
    void dims(const std::vector<int>& d) {
        s_.push_back(static_cast<char>(d.size()));
        for (int x : d) s_.push_back(static_cast<char>(x));
        last_value_ = s_.size();
    }
    void finish(const std::string& desc) {
        s_.push_back(static_cast<char>(desc.size()));
        s_ += desc;
        put16(s_, offset_at_, static_cast<std::int32_t>(s_.size() - offset_at_));
    }
    std::string s_;
    std::size_t offset_at_ = 0, last_value_ = 0;
};

std::string header(int points, int frames, float scale, int data_start, float rate) {
    std::string h(kBlock, '\0');
    h[0] = 2;  // first parameter block
    h[1] = 0x50;
    put16(h, 2, points);
    put16(h, 4, 0);                        // analog measurements per frame
    put16(h, 6, 1);                        // first frame
    put16(h, 8, std::min(frames, 65535));  // last frame
    put16(h, 10, 10);                      // max interpolation gap
    std::memcpy(&h[12], &scale, 4);        // words 7-8
    put16(h, 16, data_start);              // word 9
    put16(h, 18, 0);                       // word 10: analog samples per frame
    std::memcpy(&h[20], &rate, 4);         // words 11-12
    put16(h, 2 * 149, 12345);              // word 150: 4-character event labels
    return h;
}

}  // namespace

std::string c3d_label(const std::string& node, HandType side) {
    std::string rest = node;
    if (rest == "Leap_Root") rest = "Root";
    for (const char* p : {"Right", "Left"})
        if (rest.rfind(p, 0) == 0) rest = rest.substr(std::strlen(p));
    if (rest.rfind("Hand", 0) == 0 && rest.size() > 4) rest = rest.substr(4);
    return (side == HandType::Left ? "L_" : "R_") + rest;
}

std::string format_c3d(const MarkerTable& t) {
    if (t.frames < 1 || t.markers() < 1) throw std::invalid_argument("no frames to write as C3D points");
    if (t.markers() > 255) throw std::invalid_argument("more than 255 points for one POINT:LABELS");
    double maxc = 0;
    for (int f = 0; f < t.frames; ++f)
        for (int m = 0; m < t.markers(); ++m)
            if (t.is_valid(f, m)) {
                const Vec3 p = t.at(f, m);
                maxc = std::max({maxc, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
            }
    const float scale = static_cast<float>(-(maxc > 0 ? maxc / 32000.0 : 0.1));
    const float rate = static_cast<float>(t.rate_hz);
    std::vector<std::string> labels, desc;
    for (std::size_t i = 0; i < t.labels.size(); ++i) {
        labels.push_back(c3d_label(t.labels[i], t.sides.at(i / kHandNodes)));
        desc.push_back(t.labels[i]);
    }
    Params p;
    p.group(1, "POINT", "3-D point parameters");
    p.int16s(1, "USED", {t.markers()}, true, "Number of points", true);
    p.floats(1, "SCALE", scale, true, "3-D scale factor (negative: float data)");
    p.floats(1, "RATE", rate, true, "3-D frame rate, Hz");
    p.int16s(1, "DATA_START", {0}, true, "Block number of the 3-D data", true);
    const std::size_t data_start_at = p.last_value_at();
    p.int16s(1, "FRAMES", {std::min(t.frames, 65535)}, true, "Number of frames (see LONG_FRAMES)", true);
    p.floats(1, "LONG_FRAMES", static_cast<float>(t.frames), false, "Number of frames");
    p.chars(1, "UNITS", {"mm"}, 4, "Units of the 3-D data");
    p.chars(1, "LABELS", labels, 16, "Point labels");
    p.chars(1, "DESCRIPTIONS", desc, 32, "Point descriptions: the rosemotion node");
    p.group(2, "ANALOG", "Analog parameters");
    p.int16s(2, "USED", {0}, true, "Number of analog channels", true);
    p.floats(2, "RATE", rate, false, "Analog rate, Hz");
    p.group(3, "TRIAL", "Trial parameters");
    p.int16s(3, "ACTUAL_START_FIELD", {1, 0}, false, "First frame (low, high word)");
    p.int16s(3, "ACTUAL_END_FIELD", {t.frames & 0xffff, t.frames >> 16}, false, "Last frame (low, high word)");
    p.floats(3, "CAMERA_RATE", rate, false, "Capture rate, Hz");
    std::string params = std::string{1, 0x50, 0, 84} + p.take();
    const std::size_t blocks = (params.size() + kBlock - 1) / kBlock;
    if (blocks > 255) throw std::invalid_argument("C3D parameter section over 255 blocks");
    params.resize(blocks * kBlock, '\0');
    params[2] = static_cast<char>(blocks);
    const int data_start = 2 + static_cast<int>(blocks);
    put16(params, 4 + data_start_at, data_start);
    std::string out = header(t.markers(), t.frames, scale, data_start, rate) + params;
    out.reserve(out.size() + static_cast<std::size_t>(t.frames) * static_cast<std::size_t>(t.markers()) * 16 + kBlock);
    for (int f = 0; f < t.frames; ++f)
        for (int m = 0; m < t.markers(); ++m) {
            const bool ok = t.is_valid(f, m);
            const Vec3 c = ok ? leap_to_c3d(t.at(f, m)) : Vec3{};
            appf(out, static_cast<float>(c.x));
            appf(out, static_cast<float>(c.y));
            appf(out, static_cast<float>(c.z));
            appf(out, ok ? 0.0f : -1.0f);
        }
    out.resize((out.size() + kBlock - 1) / kBlock * kBlock, '\0');
    return out;
}

void write_c3d(const std::string& path, const MarkerTable& table) { write_file_atomic(path, format_c3d(table)); }

}  // namespace rosemotion
