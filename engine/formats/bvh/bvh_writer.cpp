// BVH writer (docs/bvh.md 3) with a locale-independent fixed-decimal
// number formatter: round(|x| * 10^d) to an integer and print its digits;
// values near a rounding tie, and large values, go through std::to_chars,
// which is exact, so the text always equals printf("%.*f").
#include "formats/bvh/bvh_writer.hpp"
#include "formats/bvh/bvh_reader.hpp"

#include "util/io_util.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <unordered_set>

#include <sys/mman.h>

namespace rosemotion {

namespace {

constexpr char kDigits2[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr double kPow10[] = {1e0, 1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,
                             1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17};
constexpr int kMaxDecimals = 17;
constexpr std::size_t kFastMax = 40;   // fast path: sign + 15 digits + '.' + 17 decimals, plus a space
constexpr std::size_t kSlowMax = 400;  // to_chars fixed of DBL_MAX with 17 decimals is 328 chars

/// Exact printf("%.*f") via std::to_chars (locale-independent). x finite.
inline char* fixed_exact(char* o, double x, int d) {
    return std::to_chars(o, o + kSlowMax, x, std::chars_format::fixed, d).ptr;
}

/// Fast path; nullptr when the value needs fixed_exact (or is not finite).
/// y = |x| * 10^D has a relative error <= 2^-53, so rounding y gives the
/// correctly rounded result unless frac(y) is within that error of 0.5.
template <int D>
inline char* fixed_fast(char* o, double x) {
    constexpr double scale = kPow10[D];
    double y = std::fabs(x) * scale;
    if (!(y < 1e15)) return nullptr;
    double whole = std::floor(y);
    double frac = y - whole;
    if (std::fabs(frac - 0.5) <= y * 4e-16) return nullptr;
    std::uint64_t r = static_cast<std::uint64_t>(whole) + (frac > 0.5 ? 1u : 0u);
    if (std::signbit(x)) *o++ = '-';
    constexpr std::uint64_t p10 = static_cast<std::uint64_t>(scale);
    std::uint64_t ip = r / p10, fp = r % p10;
    if (ip < 10) {
        *o++ = static_cast<char>('0' + ip);
    } else if (ip < 100) {
        std::memcpy(o, kDigits2 + ip * 2, 2);
        o += 2;
    } else {
        o = std::to_chars(o, o + 20, ip).ptr;
    }
    if constexpr (D > 0) {
        *o = '.';
        char* e = o + 1 + D;
        for (int i = 0; i < D / 2; ++i) {
            e -= 2;
            std::memcpy(e, kDigits2 + (fp % 100) * 2, 2);
            fp /= 100;
        }
        if constexpr (D % 2 == 1) e[-1] = static_cast<char>('0' + fp);
        o += 1 + D;
    }
    return o;
}

/// s.resize(n), reallocating with the huge-page hint when it grows.
void grow_string(std::string& s, std::size_t n) {
    if (n > s.capacity()) {
        std::string fresh;
        fresh.reserve(n);
        advise_huge_pages(fresh.data(), n);
        fresh.append(s);
        s.swap(fresh);
    }
    s.resize(n);
}

bool valid_identifier_char(char c, bool first) {
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_') return true;
    return !first && c >= '0' && c <= '9';
}

/// Growable output over a std::string: write through a raw pointer.
struct Out {
    std::string& s;
    char* p;
    char* lim;
    explicit Out(std::string& str, std::size_t reserve) : s(str) {
        std::size_t pos = s.size();
        grow_string(s, pos + reserve);
        p = s.data() + pos;
        lim = s.data() + s.size();
    }
    void ensure(std::size_t n) {
        if (static_cast<std::size_t>(lim - p) >= n) return;
        std::size_t pos = static_cast<std::size_t>(p - s.data());
        grow_string(s, std::max(s.size() * 2, pos + n + 4096));
        p = s.data() + pos;
        lim = s.data() + s.size();
    }
    void put(std::string_view v) {
        ensure(v.size());
        std::memcpy(p, v.data(), v.size());
        p += v.size();
    }
    void put(char c) {
        ensure(1);
        *p++ = c;
    }
    void finish() { s.resize(static_cast<std::size_t>(p - s.data())); }
};

struct Plan {
    std::vector<int> order;  // joints in depth-first order
    std::vector<int> depth;  // per joint
    std::vector<std::vector<int>> children;
    std::vector<int> column;  // output value k -> input column
    bool identity = true;
    int channels = 0;
};

[[noreturn]] void bad(const std::string& msg) { throw std::invalid_argument("BVH writer: " + msg); }

Plan plan(const Motion& m, bool check_values = true) {
    const auto& joints = m.skeleton.joints;
    const int n = static_cast<int>(joints.size());
    if (n == 0) bad("the skeleton has no joints");
    Plan pl;
    pl.children.resize(static_cast<std::size_t>(n));
    pl.depth.assign(static_cast<std::size_t>(n), 0);
    int roots = 0;
    for (int i = 0; i < n; ++i) {
        const Joint& j = joints[static_cast<std::size_t>(i)];
        if (j.parent < 0) {
            ++roots;
        } else if (j.parent >= i) {
            bad("joint '" + j.name + "' does not come after its parent (parent index " + std::to_string(j.parent) +
                ")");
        } else {
            pl.children[static_cast<std::size_t>(j.parent)].push_back(i);
            pl.depth[static_cast<std::size_t>(i)] = pl.depth[static_cast<std::size_t>(j.parent)] + 1;
            if (joints[static_cast<std::size_t>(j.parent)].end_site)
                bad("end site '" + joints[static_cast<std::size_t>(j.parent)].name + "' has a child");
        }
        if (j.end_site && !j.channels.empty()) bad("end site '" + j.name + "' has channels");
        if (j.end_site && j.parent < 0) bad("the root '" + j.name + "' is an end site");
        pl.channels += static_cast<int>(j.channels.size());
    }
    if (roots != 1) bad("the skeleton has " + std::to_string(roots) + " roots; BVH readers accept exactly one");
    if (joints[0].parent >= 0) bad("joint 0 is not the root");
    // Depth-first order (children in index order).
    std::vector<int> stack{0};
    while (!stack.empty()) {
        int i = stack.back();
        stack.pop_back();
        pl.order.push_back(i);
        const auto& ch = pl.children[static_cast<std::size_t>(i)];
        for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
    }
    // Value columns through first_channel; they must tile [0, channels).
    std::vector<char> used(static_cast<std::size_t>(pl.channels), 0);
    for (int i : pl.order) {
        const Joint& j = joints[static_cast<std::size_t>(i)];
        for (std::size_t c = 0; c < j.channels.size(); ++c) {
            long long col = static_cast<long long>(j.first_channel) + static_cast<long long>(c);
            if (col < 0 || col >= pl.channels || used[static_cast<std::size_t>(col)])
                bad("the first_channel layout of joint '" + j.name +
                    "' is inconsistent (call Skeleton::assign_channel_indices())");
            used[static_cast<std::size_t>(col)] = 1;
            if (col != static_cast<long long>(pl.column.size())) pl.identity = false;
            pl.column.push_back(static_cast<int>(col));
        }
    }
    if (m.frames < 0) bad("negative frame count");
    if (check_values && m.values.size() != static_cast<std::size_t>(m.frames) * static_cast<std::size_t>(pl.channels))
        bad("values has " + std::to_string(m.values.size()) +
            " numbers, expected frames x channels = " + std::to_string(m.frames) + " x " + std::to_string(pl.channels));
    if (!std::isfinite(m.frame_time_s) || !(m.frame_time_s > 0)) bad("the frame time must be a finite number > 0");
    return pl;
}

std::string joint_of_column(const Motion& m, int col) {
    for (const Joint& j : m.skeleton.joints)
        if (col >= j.first_channel && col < j.first_channel + static_cast<int>(j.channels.size()))
            return "joint '" + j.name + "' channel " +
                   to_string(j.channels[static_cast<std::size_t>(col - j.first_channel)]);
    return "column " + std::to_string(col);
}

template <int D>
void write_frames(Out& out, const Motion& m, const Plan& pl, const double* rows, int frames, bool rest_frame,
                  int first) {
    const std::size_t C = pl.column.size();
    const std::size_t row_bound = C * kFastMax + 2;
    for (int f = 0; f < frames; ++f) {
        const double* row = rows + static_cast<std::size_t>(f) * C;
        out.ensure(row_bound);
        char* o = out.p;
        for (std::size_t k = 0; k < C; ++k) {
            double x = pl.identity ? row[k] : row[pl.column[k]];
            char* q = fixed_fast<D>(o, x);
            if (!q) {
                if (!std::isfinite(x))
                    bad("value of " + joint_of_column(m, pl.column[k]) +
                        (rest_frame ? std::string(" in the rest pose")
                                    : " in frame " + std::to_string(first + f + 1) + " (index " +
                                          std::to_string(first + f) + ")") +
                        " is not finite");
                out.p = o;
                out.ensure(kSlowMax + (C - k) * kFastMax + 2);
                o = out.p;
                q = fixed_exact(o, x, D);
            }
            o = q;
            *o++ = ' ';
        }
        if (C > 0) --o;
        *o++ = '\n';
        out.p = o;
    }
}

template <int D>
void put_fixed(Out& out, double x) {
    out.ensure(kSlowMax);
    char* q = fixed_fast<D>(out.p, x);
    out.p = q ? q : fixed_exact(out.p, x, D);
}

using FramesFn = void (*)(Out&, const Motion&, const Plan&, const double*, int, bool, int);
using FixedFn = void (*)(Out&, double);

template <int... D>
constexpr FramesFn frames_table(int d, std::integer_sequence<int, D...>) {
    constexpr FramesFn t[] = {&write_frames<D>...};
    return t[d];
}
template <int... D>
constexpr FixedFn fixed_table(int d, std::integer_sequence<int, D...>) {
    constexpr FixedFn t[] = {&put_fixed<D>...};
    return t[d];
}

void check_decimals(int d) {
    if (d < 0 || d > kMaxDecimals) bad("decimals must be 0.." + std::to_string(kMaxDecimals));
}

}  // namespace

std::string format_fixed(double x, int decimals) {
    check_decimals(decimals);
    if (!std::isfinite(x)) bad("not a finite number");
    std::string s;
    Out out(s, 64);
    fixed_table(decimals, std::make_integer_sequence<int, kMaxDecimals + 1>())(out, x);
    out.finish();
    return s;
}

std::vector<std::string> bvh_output_names(const Skeleton& skeleton, const BvhWriteOptions& options) {
    std::vector<std::string> names(skeleton.joints.size());
    std::unordered_set<std::string> used;
    for (std::size_t i = 0; i < skeleton.joints.size(); ++i) {
        const Joint& j = skeleton.joints[i];
        if (j.end_site) continue;
        std::string s = j.name;
        if (options.sanitize_names) {
            for (char& c : s)
                if (!valid_identifier_char(c, false)) c = '_';
            if (s.empty()) s = "joint";
            if (!valid_identifier_char(s[0], true)) s.insert(s.begin(), '_');
            std::string base = s;
            for (int k = 2; used.count(s); ++k) s = base + "_" + std::to_string(k);
        } else {
            bool ok = !s.empty();
            for (char c : s)
                if (static_cast<unsigned char>(c) <= ' ' || c == '{' || c == '}' || c == 0x7f) ok = false;
            if (!ok) bad("joint name '" + s + "' cannot be written to BVH (set sanitize_names)");
        }
        used.insert(s);
        names[i] = std::move(s);
    }
    // End sites: what parse_bvh calls them when the file is read back.
    Skeleton named = skeleton;
    for (std::size_t i = 0; i < names.size(); ++i)
        if (!named.joints[i].end_site) named.joints[i].name = names[i];
    name_end_sites(named);
    for (std::size_t i = 0; i < names.size(); ++i)
        if (named.joints[i].end_site) names[i] = named.joints[i].name;
    return names;
}

namespace {
// HIERARCHY: the joints depth-first with explicit close braces, OFFSET and
// CHANNELS lines, an End Site under each leaf joint when the options add them.
void put_hierarchy(Out& out, const Motion& m, const Plan& pl, const std::vector<std::string>& names,
                   const BvhWriteOptions& options, FixedFn put_num) {
    const auto& joints = m.skeleton.joints;
    out.put("HIERARCHY\n");
    // One tab per level up to kMaxBvhIndent: BVH readers ignore indentation,
    // and an unbounded indent makes the hierarchy quadratic in its depth.
    auto indent = [&](int depth) {
        depth = std::min(depth, kMaxBvhIndent);
        out.ensure(static_cast<std::size_t>(depth));
        for (int t = 0; t < depth; ++t) *out.p++ = '\t';
    };
    auto offset_line = [&](const Joint& j, int depth) {
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(j.offset[a])) bad("OFFSET of joint '" + j.name + "' is not finite");
        indent(depth);
        out.put("OFFSET");
        for (int a = 0; a < 3; ++a) {
            out.put(' ');
            put_num(out, j.offset[a]);
        }
        out.put('\n');
    };
    // Depth-first with explicit close braces.
    std::vector<int> open;  // joints whose '}' is pending
    auto close_block = [&] {
        const std::size_t c = static_cast<std::size_t>(open.back());
        open.pop_back();
        const int depth = pl.depth[c];
        if (options.add_end_sites && !joints[c].end_site && pl.children[c].empty()) {
            indent(depth + 1);
            out.put("End Site\n");
            indent(depth + 1);
            out.put("{\n");
            indent(depth + 2);
            out.put("OFFSET 0 0 0\n");
            indent(depth + 1);
            out.put("}\n");
        }
        indent(depth);
        out.put("}\n");
    };
    for (int i : pl.order) {
        const Joint& j = joints[static_cast<std::size_t>(i)];
        const int depth = pl.depth[static_cast<std::size_t>(i)];
        while (!open.empty() && pl.depth[static_cast<std::size_t>(open.back())] >= depth) {
            close_block();
        }
        indent(depth);
        if (j.end_site) {
            out.put("End Site\n");
        } else {
            out.put(depth == 0 ? "ROOT " : "JOINT ");
            out.put(names[static_cast<std::size_t>(i)]);
            out.put('\n');
        }
        indent(depth);
        out.put("{\n");
        offset_line(j, depth + 1);
        if (!j.end_site) {
            indent(depth + 1);
            out.put("CHANNELS ");
            out.put(std::to_string(j.channels.size()));
            for (Channel c : j.channels) {
                out.put(' ');
                out.put(to_string(c));
            }
            out.put('\n');
        }
        open.push_back(i);
    }
    while (!open.empty()) {
        close_block();
    }
}
}  // namespace

namespace {

// Everything before the first frame's values: HIERARCHY, MOTION, Frames,
// Frame Time.
void put_header(Out& out, const Motion& m, const Plan& pl, const BvhWriteOptions& options, FixedFn put_num) {
    const std::vector<std::string> names = bvh_output_names(m.skeleton, options);
    put_hierarchy(out, m, pl, names, options, put_num);
    out.put("MOTION\nFrames: ");
    out.put(std::to_string(m.frames > 0 ? m.frames : 1));
    out.put("\nFrame Time: ");
    out.ensure(64);
    out.p = std::to_chars(out.p, out.p + 64, m.frame_time_s, std::chars_format::general, 9).ptr;
    out.put('\n');
}

// The one frame of a motion without frames: the rest pose (position
// channels carry the OFFSET they replace).
void put_rest_frame(Out& out, const Motion& m, const Plan& pl, FramesFn put_frames) {
    std::vector<double> rest(pl.column.size(), 0.0);
    for (const Joint& j : m.skeleton.joints)
        for (std::size_t c = 0; c < j.channels.size(); ++c)
            if (!is_rotation(j.channels[c]))
                rest[static_cast<std::size_t>(j.first_channel) + c] = j.offset[channel_axis(j.channels[c])];
    put_frames(out, m, pl, rest.data(), 1, true, 0);
}

std::size_t header_bound(const Motion& m) { return 4096 + m.skeleton.joints.size() * 128; }
std::size_t frames_bound(const Plan& pl, std::size_t frames, int d) {
    return frames * (pl.column.size() * static_cast<std::size_t>(d + 6) + 1);
}

}  // namespace

void append_bvh(std::string& s, const Motion& m, const BvhWriteOptions& options) {
    check_decimals(options.decimals);
    const Plan pl = plan(m);
    const int d = options.decimals;
    const FixedFn put_num = fixed_table(d, std::make_integer_sequence<int, kMaxDecimals + 1>());
    const FramesFn put_frames = frames_table(d, std::make_integer_sequence<int, kMaxDecimals + 1>());
    const std::size_t frames = static_cast<std::size_t>(m.frames > 0 ? m.frames : 1);
    Out out(s, header_bound(m) + frames_bound(pl, frames, d));
    put_header(out, m, pl, options, put_num);
    if (m.frames > 0)
        put_frames(out, m, pl, m.values.data(), m.frames, false, 0);
    else
        put_rest_frame(out, m, pl, put_frames);
    out.finish();
}

void write_bvh_streamed(const std::string& path, const Motion& header, const BvhRows& rows,
                        const BvhWriteOptions& options) {
    check_decimals(options.decimals);
    const Plan pl = plan(header, false);
    const int d = options.decimals;
    const FixedFn put_num = fixed_table(d, std::make_integer_sequence<int, kMaxDecimals + 1>());
    const FramesFn put_frames = frames_table(d, std::make_integer_sequence<int, kMaxDecimals + 1>());
    // A block of frames: values and text of ~2 MB at a time.
    constexpr int kBlock = 2048;
    std::vector<double> block(static_cast<std::size_t>(std::min(std::max(header.frames, 1), kBlock)) *
                              pl.column.size());
    write_file_atomic_streamed(path, [&](std::string& s, const std::function<void()>& flush) {
        {
            Out out(s, header_bound(header));
            put_header(out, header, pl, options, put_num);
            if (header.frames <= 0) put_rest_frame(out, header, pl, put_frames);
            out.finish();
        }
        for (int first = 0; first < header.frames; first += kBlock) {
            const int n = std::min(kBlock, header.frames - first);
            rows(first, n, block.data());
            Out out(s, frames_bound(pl, static_cast<std::size_t>(n), d));
            put_frames(out, header, pl, block.data(), n, false, first);
            out.finish();
            flush();
        }
    });
}

std::string format_bvh(const Motion& motion, const BvhWriteOptions& options) {
    std::string s;
    append_bvh(s, motion, options);
    return s;
}

void write_bvh(const std::string& path, const Motion& motion, const BvhWriteOptions& options) {
    std::string s = format_bvh(motion, options);  // throws before anything touches the disk
    write_file_atomic(path, s);
}

}  // namespace rosemotion
