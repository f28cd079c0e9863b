// BVH reader: a hand-written scanner over the whole buffer. The hierarchy is
// read as whitespace-separated tokens (so brace placement does not matter);
// joint names are the rest of their line; frame data is line based, numbers
// are parsed with fast_float. Line and column are computed from the byte
// offset only when an error or warning is reported.
#include "formats/bvh/bvh_reader.hpp"
#include "formats/bvh/bvh_writer.hpp"

#include "util/error.hpp"
#include "util/io_util.hpp"

#include <fast_float/fast_float.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>

namespace rosemotion {

namespace {

/// resize() with the huge-page hint when the vector has to reallocate.
void grow_values(std::vector<double>& v, std::size_t n) {
    if (n > v.capacity()) {
        std::vector<double> fresh;
        fresh.reserve(n);
        advise_huge_pages(fresh.data(), n * sizeof(double));
        fresh.assign(v.begin(), v.end());
        v.swap(fresh);
    }
    v.resize(n);
}

inline bool is_eol(char c) { return c == '\n' || c == '\r'; }
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
inline bool is_space(char c) { return is_blank(c) || is_eol(c); }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }
inline bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}

/// "'token'" for messages: at most 32 bytes, non-printable bytes as \xNN.
std::string quote(std::string_view tok) {
    if (tok.empty()) return "end of file";
    static const char hex[] = "0123456789abcdef";
    std::string s = "'";
    std::size_t n = std::min<std::size_t>(tok.size(), 32);
    for (std::size_t i = 0; i < n; ++i) {
        unsigned char c = static_cast<unsigned char>(tok[i]);
        if (c >= 0x20 && c < 0x7f && c != '\\') {
            s += static_cast<char>(c);
        } else {
            s += "\\x";
            s += hex[c >> 4];
            s += hex[c & 15];
        }
    }
    if (tok.size() > n) s += "...";
    s += "'";
    return s;
}

bool parse_channel(std::string_view tok, Channel& out) {
    static const char* names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    for (int i = 0; i < 6; ++i)
        if (iequals(tok, names[i])) {
            out = static_cast<Channel>(i);
            return true;
        }
    return false;
}

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/// Parses one number that must end at whitespace or `end`. Returns the end
/// of the number, or nullptr when the text there is not a number.
/// Plain decimals of at most 15 digits (what BVH files hold) take Clinger's
/// fast path: the digits m < 10^15 and 10^k (k <= 15) are exact doubles, so
/// m / 10^k is correctly rounded, the same value fast_float returns. All
/// other forms (exponents, long mantissas, inf/nan) go to fast_float.
inline const char* scan_number(const char* p, const char* end, double& v) {
    const char* s = p;
    bool neg = false;
    if (*s == '-') {
        neg = true;
        ++s;
    } else if (*s == '+') {
        ++s;
    }
    const char* q = s;
    std::uint64_t m = 0;
    while (q < end && is_digit(*q)) m = m * 10 + static_cast<unsigned>(*q++ - '0');
    std::ptrdiff_t digits = q - s, decimals = 0;
    if (q < end && *q == '.') {
        const char* f = ++q;
        while (q < end && is_digit(*q)) m = m * 10 + static_cast<unsigned>(*q++ - '0');
        decimals = q - f;
        digits += decimals;
    }
    if (digits > 0 && digits <= 15 && (q == end || is_space(*q))) {
        double x = static_cast<double>(m) / kPow10[decimals];
        v = neg ? -x : x;
        return q;
    }
    // General case. fast_float 3.x does not take a leading '+'.
    if (*p == '+') {
        ++p;
        if (p == end || !(is_digit(*p) || *p == '.')) return nullptr;
    }
    auto r = fast_float::from_chars(p, end, v);
    if (r.ec != std::errc() || (r.ptr != end && !is_space(*r.ptr))) return nullptr;
    return r.ptr;
}

class Reader {
public:
    Reader(std::string_view text, const std::string& file) : file_(file) {
        begin_ = text.data();
        end_ = text.data() + text.size();
        if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
            static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
            begin_ += 3;  // UTF-8 BOM
        p_ = begin_;
    }

    BvhReadResult run() {
        parse_hierarchy();
        parse_motion();
        Skeleton& sk = res_.motion.skeleton;
        name_end_sites(sk);
        sk.assign_channel_indices();
        return std::move(res_);
    }

private:
    struct Open {
        int joint;
        bool end_site;
        bool has_offset;
        const char* keyword;  // ROOT / JOINT / End
    };

    const std::string& file_;
    const char* begin_;
    const char* end_;
    const char* p_;
    BvhReadResult res_;

    [[noreturn]] void fail(const char* at, const std::string& msg) const {
        TextLocation loc = locate(begin_, at);
        throw InputError(file_, msg, loc.line, loc.column);
    }
    void warn(const char* at, const std::string& msg) {
        TextLocation loc = locate(begin_, at);
        res_.warnings.push_back(file_ + ":" + std::to_string(loc.line) + ": " + msg);
    }
    std::int64_t line_of(const char* at) const { return locate(begin_, at).line; }

    void skip_space() {
        while (p_ < end_ && is_space(*p_)) ++p_;
    }
    void skip_blank() {
        while (p_ < end_ && is_blank(*p_)) ++p_;
    }
    /// Next whitespace-delimited token; empty (data() == end_) at the end.
    std::string_view next_token() {
        skip_space();
        const char* s = p_;
        while (p_ < end_ && !is_space(*p_)) ++p_;
        return {s, static_cast<std::size_t>(p_ - s)};
    }
    std::string_view peek_token() {
        const char* save = p_;
        std::string_view t = next_token();
        p_ = save;
        return t;
    }
    std::string_view letters() {
        const char* s = p_;
        while (p_ < end_ && is_letter(*p_)) ++p_;
        return {s, static_cast<std::size_t>(p_ - s)};
    }

    std::string what_block(const Open& o) const {
        const auto& joints = res_.motion.skeleton.joints;
        const Joint& j = joints[static_cast<std::size_t>(o.joint)];
        if (o.end_site) return "the End Site of " + quote(joints[static_cast<std::size_t>(j.parent)].name);
        return std::string(j.parent < 0 ? "ROOT " : "JOINT ") + quote(j.name);
    }
    /// The rest of the line at `at`, quoted, for messages.
    std::string quote_line(const char* at) const {
        const char* e = at;
        while (e < end_ && !is_eol(*e)) ++e;
        while (e > at && is_blank(e[-1])) --e;
        return e == at ? std::string(at == end_ ? "end of file" : "an empty line")
                       : quote(std::string_view(at, static_cast<std::size_t>(e - at)));
    }

    /// Token on the current line (empty at the end of the line).
    std::string_view token_on_line() {
        skip_blank();
        if (p_ < end_ && is_eol(*p_)) return {p_, 0};
        return next_token();
    }
    static std::string quote_on_line(std::string_view tok, const char* end) {
        return tok.empty() && tok.data() != end ? std::string("end of line") : quote(tok);
    }

    double number_token(const std::string& what, bool same_line = false) {
        std::string_view tok = same_line ? token_on_line() : next_token();
        double v = 0;
        if (tok.empty() || !scan_number(tok.data(), end_, v))
            fail(tok.data(), "expected " + what + ", found " + quote_on_line(tok, end_));
        if (!std::isfinite(v)) fail(tok.data(), "expected a finite number for " + what + ", found " + quote(tok));
        return v;
    }

    std::int64_t integer_token(const std::string& what, std::int64_t max, bool same_line = false) {
        std::string_view tok = same_line ? token_on_line() : next_token();
        std::size_t i = (!tok.empty() && tok[0] == '+') ? 1 : 0;
        std::int64_t v = 0;
        bool ok = i < tok.size();
        for (; ok && i < tok.size(); ++i) {
            if (!is_digit(tok[i])) {
                ok = false;
                break;
            }
            v = v * 10 + (tok[i] - '0');
            if (v > max) {
                fail(tok.data(), "expected " + what + " of at most " + std::to_string(max) + ", found " + quote(tok));
            }
        }
        if (!ok) fail(tok.data(), "expected " + what + " (a non-negative integer), found " + quote_on_line(tok, end_));
        return v;
    }

    /// After ROOT/JOINT/End: the name is the rest of the line up to a "{"
    /// token. Consumes the brace when it is on that line.
    std::string_view name_on_line(bool& brace) {
        skip_blank();
        const char* s = p_;
        const char* e = p_;
        brace = false;
        while (p_ < end_ && !is_eol(*p_)) {
            const char* t = p_;
            while (p_ < end_ && !is_space(*p_)) ++p_;
            std::string_view tok(t, static_cast<std::size_t>(p_ - t));
            if (tok == "{") {
                brace = true;
                break;
            }
            if (tok.size() > 1 && tok.back() == '{') {  // "Hips{"
                e = p_ - 1;
                brace = true;
                break;
            }
            e = p_;
            skip_blank();
        }
        return {s, static_cast<std::size_t>(e - s)};
    }

    void open_block(std::vector<Open>& stack, const char* keyword, int parent, bool end_site) {
        auto& joints = res_.motion.skeleton.joints;
        bool brace = false;
        const char* name_at = p_;
        std::string_view name = name_on_line(brace);
        Joint j;
        j.parent = parent;
        j.end_site = end_site;
        if (end_site) {
            std::string_view first = name.substr(0, std::min(name.size(), name.find_first_of(" \t\v\f")));
            if (!iequals(first.substr(0, 4), "Site"))
                fail(first.empty() ? name_at : first.data(),
                     "expected 'Site' after 'End', found " +
                         (first.empty() ? std::string("end of line") : quote(first)));
            // "End Site4" (docs/bvh.md 2.3): unambiguous, so read as "End Site".
            if (first.size() > 4)
                warn(first.data(), "'End " + std::string(first) + "' read as 'End Site' (most BVH readers refuse it)");
        } else {
            if (name.empty())
                fail(name_at, std::string("expected a joint name after ") + (parent < 0 ? "ROOT" : "JOINT") +
                                  ", found end of line");
            j.name.assign(name);
        }
        if (stack.size() >= static_cast<std::size_t>(kMaxBvhDepth))
            fail(keyword, "expected at most " + std::to_string(kMaxBvhDepth) + " nested joint levels, found a " +
                              std::string(end_site ? "End Site" : "JOINT") + " at level " +
                              std::to_string(stack.size() + 1));
        joints.push_back(std::move(j));
        int index = static_cast<int>(joints.size()) - 1;
        stack.push_back({index, end_site, false, keyword});
        if (!brace) {
            std::string_view tok = next_token();
            if (tok != "{")
                fail(tok.data(), "expected '{' after " + what_block(stack.back()) + ", found " + quote(tok));
        }
    }

    void parse_hierarchy() {
        auto& joints = res_.motion.skeleton.joints;
        std::string_view tok = next_token();
        if (!iequals(tok, "HIERARCHY"))
            fail(tok.data(), "expected HIERARCHY at the start of a BVH file, found " + quote(tok));
        std::vector<Open> stack;
        int roots = 0;
        for (;;) {
            tok = next_token();
            if (stack.empty()) {
                if (iequals(tok, "ROOT")) {
                    if (++roots == 2) warn(tok.data(), "more than one ROOT; most BVH readers accept only one");
                    open_block(stack, tok.data(), -1, false);
                    continue;
                }
                if (iequals(tok, "MOTION") && !joints.empty()) return;
                fail(tok.data(), std::string(joints.empty() ? "expected ROOT" : "expected MOTION or another ROOT") +
                                     ", found " + quote(tok));
            }
            Open top = stack.back();
            Joint& j = joints[static_cast<std::size_t>(top.joint)];
            if (tok == "}") {
                if (!top.has_offset) fail(tok.data(), "expected OFFSET in " + what_block(top) + ", found '}'");
                stack.pop_back();
                continue;
            }
            if (iequals(tok, "OFFSET")) {
                if (top.has_offset) fail(tok.data(), "expected one OFFSET in " + what_block(top) + ", found a second");
                for (int a = 0; a < 3; ++a) j.offset[a] = number_token("an OFFSET value of " + what_block(top));
                stack.back().has_offset = true;
                continue;
            }
            if (!top.end_site) {
                if (iequals(tok, "CHANNELS")) {
                    if (!j.channels.empty())
                        fail(tok.data(), "expected one CHANNELS line in " + what_block(top) + ", found a second");
                    auto n = integer_token("a channel count", 1 << 20);
                    for (std::int64_t c = 0; c < n; ++c) {
                        std::string_view name = next_token();
                        Channel ch;
                        if (!parse_channel(name, ch))
                            fail(name.data(),
                                 "expected a channel name (Xposition, Yposition, Zposition, Xrotation, "
                                 "Yrotation, Zrotation) for channel " +
                                     std::to_string(c + 1) + " of " + std::to_string(n) + " of " + what_block(top) +
                                     ", found " + quote(name));
                        joints[static_cast<std::size_t>(top.joint)].channels.push_back(ch);
                    }
                    continue;
                }
                if (iequals(tok, "JOINT")) {
                    open_block(stack, tok.data(), top.joint, false);
                    continue;
                }
                if (iequals(tok, "End")) {
                    open_block(stack, tok.data(), top.joint, true);
                    continue;
                }
            }
            if (tok.empty() || iequals(tok, "MOTION") || iequals(tok, "ROOT"))
                fail(tok.data(), "expected '}' to close " + what_block(top) + " opened at line " +
                                     std::to_string(line_of(top.keyword)) + ", found " + quote(tok));
            fail(tok.data(), std::string("expected ") +
                                 (top.end_site ? "OFFSET or '}'" : "OFFSET, CHANNELS, JOINT, End Site or '}'") +
                                 " in " + what_block(top) + ", found " + quote(tok));
        }
    }

    /// "Frames" / "Frame Time" style keyword followed by ':'.
    void expect_keyword_colon(const char* at, std::string_view word, const char* display) {
        std::string_view w = letters();
        if (!iequals(w, word))
            fail(at, std::string("expected '") + display + "' after MOTION, found " + quote_line(at));
    }

    void parse_motion() {
        Motion& m = res_.motion;
        // Frames: N
        skip_space();
        const char* frames_at = p_;
        expect_keyword_colon(frames_at, "Frames", "Frames:");
        skip_blank();
        if (p_ >= end_ || *p_ != ':') fail(p_, "expected ':' after 'Frames', found " + quote(peek_token()));
        ++p_;
        std::int64_t declared = integer_token("a frame count", INT_MAX, true);
        // Frame Time: t
        skip_space();
        const char* time_at = p_;
        std::string_view w = letters();
        if (iequals(w, "Frame")) {
            skip_blank();
            w = letters();
            if (!iequals(w, "Time")) fail(time_at, "expected 'Frame Time:', found " + quote_line(time_at));
        } else if (!iequals(w, "FrameTime")) {
            fail(time_at, "expected 'Frame Time:' after the Frames: line, found " + quote_line(time_at));
        }
        skip_blank();
        if (p_ >= end_ || *p_ != ':') fail(p_, "expected ':' after 'Frame Time', found " + quote(peek_token()));
        ++p_;
        m.frame_time_s = number_token("the frame time in seconds", true);
        if (!(m.frame_time_s > 0)) warn(time_at, "Frame Time is not positive");
        skip_blank();
        if (p_ < end_ && !is_eol(*p_))
            fail(p_, "expected the end of the Frame Time line, found " + quote(peek_token()));
        parse_frames(declared, frames_at);
    }

    enum class Line { ok, short_line, not_number, not_finite, too_many };

    void parse_frames(std::int64_t declared, const char* frames_at) {
        Motion& m = res_.motion;
        const std::int64_t C = m.skeleton.channel_count();
        const char* p = p_;
        const char* const end = end_;
        if (C == 0) {  // a hierarchy without channels: nothing to read per frame
            m.frames = static_cast<int>(declared);
            p_ = p;
            skip_space();
            if (p_ < end) warn(p_, "the skeleton has no channels; ignoring the text after Frame Time");
            return;
        }
        // Capacity estimate: a frame line needs at least 2*C bytes.
        std::int64_t possible = static_cast<std::int64_t>(end - p) / (2 * C) + 1;
        std::int64_t cap = std::max<std::int64_t>(1, std::min(declared, possible));
        std::vector<double>& values = m.values;
        grow_values(values, static_cast<std::size_t>(cap * C));
        std::int64_t n = 0;
        for (;;) {
            while (p < end && is_space(*p)) ++p;  // line ends and blank lines
            if (p == end) break;
            if (n == cap) {
                cap = std::max(cap + 1, std::min(possible, cap * 2));
                grow_values(values, static_cast<std::size_t>(cap * C));
            }
            const char* line_start = p;
            double* row = values.data() + n * C;
            Line status = Line::ok;
            const char* bad = p;
            for (std::int64_t k = 0; k < C; ++k) {
                while (p < end && is_blank(*p)) ++p;
                if (p == end || is_eol(*p)) {
                    status = Line::short_line;
                    bad = p;
                    break;
                }
                double v;
                const char* q = scan_number(p, end, v);
                if (!q) {
                    status = Line::not_number;
                    bad = p;
                    break;
                }
                if (!std::isfinite(v)) {
                    status = Line::not_finite;
                    bad = p;
                    break;
                }
                row[k] = v;
                p = q;
            }
            if (status == Line::ok) {
                while (p < end && is_blank(*p)) ++p;
                if (p < end && !is_eol(*p)) {
                    status = Line::too_many;
                    bad = p;
                }
            }
            if (status == Line::ok) {
                if (++n > INT_MAX) fail(line_start, "expected at most 2147483647 frames");
                continue;
            }
            if (n < declared || status == Line::not_finite) frame_error(status, bad, line_start, n, C);
            // Past the declared frames: the rest is junk.
            std::int64_t lines = count_lines(line_start, end);
            warn(line_start, "ignoring " + std::to_string(lines) + " line" + (lines == 1 ? "" : "s") +
                                 " after the last frame (not a frame of " + std::to_string(C) + " values)");
            break;
        }
        values.resize(static_cast<std::size_t>(n * C));
        if (values.capacity() > values.size() + values.size() / 2) values.shrink_to_fit();
        m.frames = static_cast<int>(n);
        if (n != declared)
            warn(frames_at, "Frames: declares " + std::to_string(declared) + " frames but the file has " +
                                std::to_string(n) + " frame lines; using " + std::to_string(n));
        p_ = p;
    }

    static std::int64_t count_lines(const char* p, const char* end) {
        std::int64_t lines = 0;
        while (p < end) {
            while (p < end && is_space(*p)) ++p;
            if (p == end) break;
            ++lines;
            while (p < end && !is_eol(*p)) ++p;
        }
        return lines;
    }

    [[noreturn]] void frame_error(Line status, const char* bad, const char* line_start, std::int64_t n,
                                  std::int64_t C) {
        std::string frame = "frame " + std::to_string(n + 1);
        const char* line_end = line_start;
        while (line_end < end_ && !is_eol(*line_end)) ++line_end;
        const char* tok_end = bad;
        while (tok_end < end_ && !is_space(*tok_end)) ++tok_end;
        std::string_view tok(bad, static_cast<std::size_t>(tok_end - bad));
        switch (status) {
            case Line::short_line: {
                std::int64_t found = 0;
                for (const char* q = line_start; q < line_end;) {
                    while (q < line_end && is_blank(*q)) ++q;
                    if (q == line_end) break;
                    ++found;
                    while (q < line_end && !is_space(*q)) ++q;
                }
                fail(bad, "expected " + std::to_string(C) + " values in " + frame + ", found " + std::to_string(found) +
                              (bad == end_ ? " (the file ends here)" : ""));
            }
            case Line::not_number:
                fail(bad, "expected a number (value " + std::to_string(value_index(line_start, bad) + 1) + " of " +
                              std::to_string(C) + " in " + frame + "), found " + quote(tok));
            case Line::not_finite:
                fail(bad, "expected a finite number (value " + std::to_string(value_index(line_start, bad) + 1) +
                              " of " + std::to_string(C) + " in " + frame + "), found " + quote(tok));
            case Line::too_many:
            default: {
                std::int64_t found = C;
                for (const char* q = bad; q < line_end;) {
                    while (q < line_end && is_blank(*q)) ++q;
                    if (q == line_end) break;
                    ++found;
                    while (q < line_end && !is_space(*q)) ++q;
                }
                fail(bad, "expected " + std::to_string(C) + " values in " + frame + ", found " + std::to_string(found));
            }
        }
    }

    std::int64_t value_index(const char* line_start, const char* at) const {
        std::int64_t k = 0;
        for (const char* q = line_start; q < at;) {
            while (q < at && is_blank(*q)) ++q;
            if (q == at) break;
            ++k;
            while (q < at && !is_space(*q)) ++q;
        }
        return k;
    }
};

}  // namespace

void name_end_sites(Skeleton& skeleton) {
    std::unordered_set<std::string> taken;
    for (const Joint& j : skeleton.joints)
        if (!j.end_site) taken.insert(j.name);
    for (Joint& j : skeleton.joints) {
        if (!j.end_site) continue;
        std::string base =
            (j.parent >= 0 ? skeleton.joints[static_cast<std::size_t>(j.parent)].name : std::string("End")) + "_Nub";
        std::string name = base;
        for (int k = 2; taken.count(name); ++k) name = base + "_" + std::to_string(k);
        taken.insert(name);
        j.name = std::move(name);
    }
}

BvhReadResult parse_bvh(std::string_view text, const std::string& file) { return Reader(text, file).run(); }

namespace {

/// Reads a large regular file straight into a huge-page-advised buffer
/// (read_file's 4 KiB-page growth costs as much as parsing on 40 MB files).
/// Returns false for anything unusual; read_file then reads the file or
/// reports the error in its words.
bool read_large_file(const std::string& path, std::string& text) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    struct stat st {};
    bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= (8 << 20);
    if (ok) {
        const std::size_t size = static_cast<std::size_t>(st.st_size);
        text.reserve(size + 1);
        advise_huge_pages(text.data(), size);
        text.resize(size);
        std::size_t got = 0;
        char more[1 << 16];
        for (;;) {
            char* dst = got < size ? text.data() + got : more;
            std::size_t room = got < size ? size - got : sizeof more;
            ssize_t n = ::read(fd, dst, room);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) {
                ok = false;
                break;
            }
            if (n == 0) break;
            if (dst == more) text.append(more, static_cast<std::size_t>(n));  // the file grew
            got += static_cast<std::size_t>(n);
        }
        if (ok && got < size) text.resize(got);
    }
    ::close(fd);
    if (!ok) text.clear();
    return ok;
}

}  // namespace

void check_bvh_head(std::string_view h, std::int64_t file_size, const std::string& path) {
    constexpr std::size_t kEnough = 4096;  // white space before HIERARCHY beyond this is not a BVH
    std::size_t at = h.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
    while (at < h.size() && is_space(h[at])) ++at;
    const bool whole = static_cast<std::int64_t>(h.size()) >= file_size;  // the head is the whole file
    if (at == h.size() && (whole || h.size() < kEnough)) return;          // blank: the parser says what is missing
    constexpr std::string_view kWord = "HIERARCHY";
    const std::string_view word = h.substr(at, kWord.size());
    const bool ok =
        word.size() == kWord.size() ? iequals(word, kWord) : whole && iequals(word, kWord.substr(0, word.size()));
    if (ok) return;
    std::size_t e = at;
    while (e < h.size() && !is_space(h[e])) ++e;
    const TextLocation loc = locate(h.data(), h.data() + at);
    const std::string size = std::to_string(file_size);
    throw InputError(path,
                     at == h.size()
                         ? "not a BVH file: nothing but white space in the first " + std::to_string(h.size()) +
                               " bytes (of " + size + ")"
                         : "expected HIERARCHY at the start of a BVH file, found " + quote(h.substr(at, e - at)) +
                               " (the file's " + size + " bytes were not read)",
                     loc.line, loc.column);
}

BvhReadResult read_bvh(const std::string& path) {
    {
        std::int64_t size = 0;
        const std::string head = read_head(path, 4096, &size);
        check_bvh_head(head, size, path);
    }
    std::string text;
    if (!read_large_file(path, text)) text = read_file(path);
    return parse_bvh(text, path);
}

}  // namespace rosemotion
