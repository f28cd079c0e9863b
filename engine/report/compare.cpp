// Reference tables, the angle series of our files, and the comparison maths
// of docs/report.md 3.
#include "report/compare.hpp"

#include "edit/edit_input.hpp"
#include "formats/input.hpp"
#include "formats/take/take_file.hpp"
#include "solve/angles.hpp"
#include "solve/solver.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace rosemotion::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string trim(std::string_view s) {
    std::size_t a = 0, b = s.size();
    while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r' || s[a] == '"')) ++a;
    while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r' || s[b - 1] == '"')) --b;
    return std::string(s.substr(a, b - a));
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    while (start <= text.size()) {
        std::size_t nl = text.find('\n', start);
        if (nl == std::string::npos) nl = text.size();
        std::string line = text.substr(start, nl - start);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        out.push_back(std::move(line));
        start = nl + 1;
    }
    if (!out.empty() && out.back().empty()) out.pop_back();
    return out;
}

// The separator of a table line: tab, then semicolon, then comma.
char separator_of(const std::string& line) {
    if (line.find('\t') != std::string::npos) return '\t';
    if (line.find(';') != std::string::npos) return ';';
    return ',';
}

std::vector<std::string> cells_of(const std::string& line, char sep) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        std::size_t p = line.find(sep, start);
        out.push_back(
            trim(std::string_view(line).substr(start, p == std::string::npos ? std::string::npos : p - start)));
        if (p == std::string::npos) return out;
        start = p + 1;
    }
}

bool parse_number(const std::string& s, double& v) {
    if (s.empty()) return false;
    const char* b = s.data();
    if (*b == '+') ++b;
    auto [p, ec] = std::from_chars(b, s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

// Column (1-based) of cell k of a line split at `sep`.
std::int64_t column_of(const std::string& line, char sep, std::size_t k) {
    std::size_t pos = 0;
    for (std::size_t i = 0; i < k; ++i) pos = line.find(sep, pos) + 1;
    return static_cast<std::int64_t>(pos) + 1;
}

void check_increasing(const AngleSeries& s, const std::string& name, std::int64_t line, double t) {
    if (!s.t_s.empty() && !(t > s.t_s.back()))
        throw InputError(name, "time " + std::to_string(t) + " s is not after the previous row's", line);
}

bool is_tracker_header(const std::vector<std::string>& c) {
    if (c.size() < 7 || lower(c[0]) != "t") return false;
    for (int k = 0; k < 6; ++k)
        if (lower(c[static_cast<std::size_t>(1 + k)]).rfind(k % 2 == 0 ? "x" : "y", 0) != 0) return false;
    return true;
}

}  // namespace

TableKind sniff_table(const std::string& text) {
    const auto lines = lines_of(text.substr(0, 8192));
    int numeric_rows = 0;
    for (std::size_t i = 0; i < lines.size() && i < 12; ++i) {
        const std::string& l = lines[i];
        if (l.empty() || l[0] == '#') continue;
        const auto c = cells_of(l, separator_of(l));
        if (lower(c[0]) == "frame" && c.size() >= 3 && lower(c[1]) == "time_s") return TableKind::None;
        if (is_tracker_header(c)) return TableKind::Tracker;
        double a = 0, b = 0;
        if (c.size() >= 2 && parse_number(c[0], a) && parse_number(c[1], b)) ++numeric_rows;
    }
    return numeric_rows >= 1 ? TableKind::TimeAngle : TableKind::None;
}

AngleSeries parse_tracker_table(const std::string& text, const std::string& name) {
    AngleSeries s;
    s.source = name;
    s.label = "reference: Tracker angle at B";
    const auto lines = lines_of(text);
    std::size_t i = 0;
    char sep = ',';
    for (; i < lines.size(); ++i) {
        sep = separator_of(lines[i]);
        if (is_tracker_header(cells_of(lines[i], sep))) break;
    }
    if (i == lines.size())
        throw InputError(name,
                         "no Tracker column header (a line 't, x, y, x, y, x, y': time and the x, y of three "
                         "points A, B, C)");
    for (++i; i < lines.size(); ++i) {
        const std::string& l = lines[i];
        const auto line_no = static_cast<std::int64_t>(i + 1);
        if (trim(l).empty()) continue;
        const auto c = cells_of(l, sep);
        if (c.size() < 7)
            throw InputError(name, "expected 7 cells (t and x, y of A, B, C), found " + std::to_string(c.size()),
                             line_no);
        double v[7];
        bool missing = false;
        for (std::size_t k = 0; k < 7; ++k) {
            if (c[k].empty()) {
                missing = true;
                continue;
            }
            if (!parse_number(c[k], v[k]))
                throw InputError(name, "'" + c[k] + "' is not a number", line_no, column_of(l, sep, k));
        }
        if (missing) {
            ++s.skipped_rows;
            continue;
        }
        const double ax = v[1] - v[3], ay = v[2] - v[4], cx = v[5] - v[3], cy = v[6] - v[4];
        const double na = std::hypot(ax, ay), nc = std::hypot(cx, cy);
        if (na <= 0 || nc <= 0) throw InputError(name, "point B coincides with A or C", line_no);
        check_increasing(s, name, line_no, v[0]);
        const double interior = std::atan2(std::abs(ax * cy - ay * cx), ax * cx + ay * cy) * 180.0 / M_PI;
        s.t_s.push_back(v[0]);
        s.deg.push_back(180.0 - interior);
    }
    if (s.size() < 2) throw InputError(name, "the Tracker table has fewer than 2 complete rows");
    return s;
}

AngleSeries parse_time_angle_csv(const std::string& text, const std::string& name) {
    AngleSeries s;
    s.source = name;
    s.label = "reference: time, angle";
    const auto lines = lines_of(text);
    bool header_seen = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& l = lines[i];
        const auto line_no = static_cast<std::int64_t>(i + 1);
        if (trim(l).empty() || l[0] == '#') continue;
        const char sep = separator_of(l);
        const auto c = cells_of(l, sep);
        double t = 0, a = 0;
        const bool t_ok = c.size() >= 2 && parse_number(c[0], t);
        if (!t_ok && !header_seen && s.t_s.empty()) {  // one header line
            header_seen = true;
            continue;
        }
        if (c.size() < 2) throw InputError(name, "expected time and angle, found one cell", line_no);
        if (!t_ok) throw InputError(name, "'" + c[0] + "' is not a time in seconds", line_no, 1);
        if (c[1].empty()) {
            ++s.skipped_rows;
            continue;
        }
        if (!parse_number(c[1], a))
            throw InputError(name, "'" + c[1] + "' is not an angle in degrees", line_no, column_of(l, sep, 1));
        check_increasing(s, name, line_no, t);
        s.t_s.push_back(t);
        s.deg.push_back(a);
    }
    if (s.size() < 2) throw InputError(name, "fewer than 2 rows of time and angle");
    return s;
}

namespace {

// Flexion is the negative X angle for the wrist and the finger nodes
// (docs/anyscript.md: WristFlexionVec, MCP/PIP/DIPFlexionVec = -X).
bool flexion_is_negative_x(const std::string& joint) {
    const std::string l = lower(joint);
    const auto hand = l.find("hand");
    return hand != std::string::npos && l.find("elbow") == std::string::npos;
}

std::string axis_label(const std::string& joint, int axis, bool negate) {
    const char* xyz[3] = {"X", "Y", "Z"};
    return joint + (negate ? " flexion (-X)" : std::string(" ") + xyz[axis]);
}

// Our angle CSV (formats/csv/angles_csv.hpp): rows of one joint.
AngleSeries parse_our_csv(const std::string& text, const std::string& name, const std::string& joint, int axis) {
    AngleSeries s;
    s.source = name;
    const auto lines = lines_of(text);
    std::vector<std::string> joints;
    std::string found;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& l = lines[i];
        if (l.empty() || l[0] == '#' || l.rfind("frame,", 0) == 0) continue;
        const auto c = cells_of(l, ',');
        const auto line_no = static_cast<std::int64_t>(i + 1);
        if (c.size() < 6) throw InputError(name, "expected frame,time_s,joint,x_deg,y_deg,z_deg", line_no);
        if (std::find(joints.begin(), joints.end(), c[2]) == joints.end()) joints.push_back(c[2]);
        const std::string lj = lower(c[2]), want = lower(joint);
        if (lj != want &&
            !(lj.size() > want.size() && lj.ends_with(want) && lj.find("hand") + 4 == lj.size() - want.size()))
            continue;
        found = c[2];
        double t = 0, v = 0;
        if (!parse_number(c[1], t))
            throw InputError(name, "'" + c[1] + "' is not a time", line_no, column_of(l, ',', 1));
        const std::string& cell = c[static_cast<std::size_t>(3 + axis)];
        if (cell.empty()) {  // not measured (no arm data)
            ++s.skipped_rows;
            continue;
        }
        if (!parse_number(cell, v)) throw InputError(name, "'" + cell + "' is not an angle", line_no);
        check_increasing(s, name, line_no, t);
        s.t_s.push_back(t);
        s.deg.push_back(v);
    }
    if (found.empty()) {
        std::string list;
        for (std::size_t k = 0; k < joints.size() && k < 12; ++k) list += (k ? ", " : "") + joints[k];
        throw InputError(
            name, "no joint '" + joint + "' in the table (joints: " + list + (joints.size() > 12 ? ", ..." : "") + ")");
    }
    s.label = found;
    return s;
}

// A joint of a JointAngles table by full or short name (Index3).
int find_joint(const JointAngles& a, const std::string& joint) {
    const std::string want = lower(joint);
    for (std::size_t j = 0; j < a.joints.size(); ++j) {
        const std::string l = lower(a.joints[j]);
        if (l == want) return static_cast<int>(j);
        const auto h = l.find("hand");
        if (h != std::string::npos && l.substr(h + 4) == want) return static_cast<int>(j);
    }
    return -1;
}

[[noreturn]] void unknown_joint(const std::string& path, const std::string& joint, const JointAngles& a) {
    std::string list;
    for (std::size_t k = 0; k < a.joints.size() && k < 12; ++k) list += (k ? ", " : "") + a.joints[k];
    throw InputError(path, "no joint '" + joint + "' (joints: " + list + (a.joints.size() > 12 ? ", ..." : "") +
                               "; the full list: rosemotion convert IN OUT.csv)");
}

AngleSeries series_of(const JointAngles& a, const std::string& path, const std::string& joint, int axis) {
    const int j = find_joint(a, joint);
    if (j < 0) unknown_joint(path, joint, a);
    AngleSeries s;
    s.source = path;
    s.label = a.joints[static_cast<std::size_t>(j)];
    for (int f = 0; f < a.frames(); ++f) {
        if (j <= 2 && !a.wrist_measured(f)) {
            ++s.skipped_rows;
            continue;
        }
        s.t_s.push_back(a.times_s[static_cast<std::size_t>(f)]);
        s.deg.push_back(a.at(f, j)[axis]);
    }
    return s;
}

// A take, recording or edit solved (first-frame reference) for the joint's hand.
JointAngles solve_file(const std::string& path, const std::string& joint) {
    std::shared_ptr<const FrameStore> store;
    std::vector<int> frames;
    SolveOptions opt;
    if (file_is_edit(path)) {
        OpenedEdit e = open_edit_input(path);
        store = e.store;
        frames = e.clip_frames;
        opt.list_in = e.in;
        opt.list_out = e.out;
        opt.hand = e.session().state().settings.hand;
        opt.reference = e.session().state().settings.reference;
    } else {
        store = read_frame_store(path);
        frames = all_source_frames(store->frames());
    }
    const std::string l = lower(joint);
    if (l.rfind("left", 0) == 0) opt.hand = HandType::Left;
    if (l.rfind("right", 0) == 0) opt.hand = HandType::Right;
    if (l.rfind("left", 0) != 0 && l.rfind("right", 0) != 0 && !file_is_edit(path)) {
        bool right = false;  // a short name: the right hand if the file has it, else the left
        for (int f = 0; f < store->frames() && !right; ++f) right = store->has_hand(f, HandType::Right);
        opt.hand = right ? HandType::Right : HandType::Left;
    }
    auto cache = TrackCache::build(store);
    return angles_of(solve(*cache, frames, opt), ArmEstimate::NotMeasured);
}

}  // namespace

AngleSeries load_angle_series(const std::string& path, const std::string& joint, int axis, bool flexion) {
    if (axis < 0 || axis > 2) throw std::invalid_argument("axis must be 0, 1 or 2");
    const std::string head = read_head(path, 8192);
    AngleSeries s;
    const bool take = head.rfind("\x89RMTAKE\n", 0) == 0;
    const TableKind kind = take ? TableKind::None : sniff_table(head);
    if (kind == TableKind::Tracker) return parse_tracker_table(read_file(path), path);
    if (kind == TableKind::TimeAngle) return parse_time_angle_csv(read_file(path), path);
    const bool our_csv = !take && (head.find("frame,time_s,joint") != std::string::npos);
    if (our_csv) {
        s = parse_our_csv(read_file(path), path, joint, axis);
    } else if (!take && !file_is_edit(path) && sniff_input(head, path) == InputKind::Bvh) {
        LoadedInput in = load_input(path);
        return angle_series_of(angles_of(in.bvh->motion), path, joint, axis, flexion);
    } else {
        return angle_series_of(solve_file(path, joint), path, joint, axis, flexion);
    }
    const bool negate = flexion && axis == 0 && flexion_is_negative_x(s.label);
    if (negate)
        for (double& v : s.deg) v = -v;
    s.label = axis_label(s.label, axis, negate);
    if (s.size() < 2) throw InputError(path, "fewer than 2 frames with a value of " + s.label);
    return s;
}

AngleSeries angle_series_of(const JointAngles& angles, const std::string& source, const std::string& joint, int axis,
                            bool flexion) {
    AngleSeries s = series_of(angles, source, joint, axis);
    const bool negate = flexion && axis == 0 && flexion_is_negative_x(s.label);
    if (negate)
        for (double& v : s.deg) v = -v;
    s.label = axis_label(s.label, axis, negate);
    if (s.size() < 2) throw InputError(source, "fewer than 2 frames with a value of " + s.label);
    return s;
}

namespace {

double median_interval(const AngleSeries& s) {
    std::vector<double> d(s.t_s.size() - 1);
    for (std::size_t i = 1; i < s.t_s.size(); ++i) d[i - 1] = s.t_s[i] - s.t_s[i - 1];
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return d[d.size() / 2];
}

// Values of s at the given times of s's own clock (ascending), linearly
// interpolated; NaN outside it and inside gaps of more than 2.5 median intervals.
std::vector<double> values_at(const AngleSeries& s, const std::vector<double>& times) {
    std::vector<double> out(times.size(), kNaN);
    const double max_gap = 2.5 * median_interval(s);
    std::size_t k = 0;
    for (std::size_t i = 0; i < times.size(); ++i) {
        const double t = times[i];
        if (t < s.t_s.front() - 1e-9 || t > s.t_s.back() + 1e-9) continue;
        while (k + 2 < s.t_s.size() && s.t_s[k + 1] <= t) ++k;
        const double ta = s.t_s[k], tb = s.t_s[k + 1];
        if (tb - ta > max_gap) continue;
        const double u = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
        out[i] = s.deg[k] + (s.deg[k + 1] - s.deg[k]) * u;
    }
    return out;
}

// The same at t0 + i*dt, i < n.
std::vector<double> resample(const AngleSeries& s, double t0, double dt, int n) {
    std::vector<double> times(static_cast<std::size_t>(std::max(n, 0)));
    for (int i = 0; i < n; ++i) times[static_cast<std::size_t>(i)] = t0 + i * dt;
    return values_at(s, times);
}

struct Grid {
    double t0 = 0, dt = 0;
    std::vector<double> v;
};

Grid grid_of(const AngleSeries& s, double dt) {
    const int n = static_cast<int>(std::floor((s.t_s.back() - s.t_s.front()) / dt + 1e-9)) + 1;
    return {s.t_s.front(), dt, resample(s, s.t_s.front(), dt, n)};
}

// Pearson r of a[j + k] and b[j] over the pairs where both have values;
// NaN with fewer than `min_pairs` pairs.
double lag_correlation(const std::vector<double>& a, const std::vector<double>& b, long k, long min_pairs) {
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    long n = 0;
    const long j0 = std::max(0L, -k), j1 = std::min(static_cast<long>(b.size()), static_cast<long>(a.size()) - k);
    for (long j = j0; j < j1; ++j) {
        const double x = a[static_cast<std::size_t>(j + k)], y = b[static_cast<std::size_t>(j)];
        if (std::isnan(x) || std::isnan(y)) continue;
        sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y, ++n;
    }
    if (n < min_pairs) return kNaN;
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
    if (va <= 0 || vb <= 0) return kNaN;
    return (sab - sa * sb / n) / std::sqrt(va * vb);
}

// Best lag of b against a in [k_lo, k_hi] (grid steps), and its r.
std::pair<long, double> best_lag(const std::vector<double>& a, const std::vector<double>& b, long k_lo, long k_hi,
                                 long min_pairs) {
    long best = k_lo;
    double best_r = -2;
    for (long k = k_lo; k <= k_hi; ++k) {
        const double r = lag_correlation(a, b, k, min_pairs);
        if (!std::isnan(r) && r > best_r) best_r = r, best = k;
    }
    return {best, best_r};
}

// The coarse search: r at every lag of [k_lo, k_hi]; of the local peaks
// within kPeakTie of the highest, the one nearest to offset 0 (a repeated
// movement correlates as well one cycle off; docs/report.md 3.3). The
// other such peaks' lags go to `others`.
constexpr double kPeakTie = 0.002;
std::pair<long, double> coarse_lag(const std::vector<double>& a, const std::vector<double>& b, long k_lo, long k_hi,
                                   long min_pairs, double base, double dt, std::vector<long>& others) {
    std::vector<double> r(static_cast<std::size_t>(std::max(0L, k_hi - k_lo + 1)), kNaN);
    double top = -2;
    for (long k = k_lo; k <= k_hi; ++k) {
        const double v = lag_correlation(a, b, k, min_pairs);
        r[static_cast<std::size_t>(k - k_lo)] = v;
        if (!std::isnan(v)) top = std::max(top, v);
    }
    std::vector<long> peaks;
    auto at = [&](long k) { return k < k_lo || k > k_hi ? -3.0 : std::isnan(r[k - k_lo]) ? -3.0 : r[k - k_lo]; };
    for (long k = k_lo; k <= k_hi; ++k)
        if (at(k) >= top - kPeakTie && at(k) >= at(k - 1) && at(k) >= at(k + 1)) peaks.push_back(k);
    if (peaks.empty()) return {k_lo, -2};
    long best = peaks[0];
    for (long k : peaks)
        if (std::abs(base + k * dt) < std::abs(base + best * dt)) best = k;
    for (long k : peaks)
        if (std::abs(k - best) > 2) others.push_back(k);
    return {best, at(best)};
}

// The cross-correlation search of docs/report.md 3.3; returns the offset
// (ours time = ref time + offset) and the peak r.
std::pair<double, double> search_offset(const AngleSeries& ours, const AngleSeries& ref, double dt,
                                        const CompareOptions& o, std::vector<double>& other_peaks) {
    const double shorter = std::min(ours.t_s.back() - ours.t_s.front(), ref.t_s.back() - ref.t_s.front());
    const double base = ours.t_s.front() - ref.t_s.front();  // offset at lag 0
    // Coarse: about 3000 samples over the longer series.
    const double longer = std::max(ours.t_s.back() - ours.t_s.front(), ref.t_s.back() - ref.t_s.front());
    const double dtc = std::max(dt, longer / 3000);
    const Grid a = grid_of(ours, dtc), b = grid_of(ref, dtc);
    const long min_c = std::max(10L, static_cast<long>(0.5 * shorter / dtc));
    long lo = -static_cast<long>(b.v.size()), hi = static_cast<long>(a.v.size());
    if (o.max_offset_s > 0) {
        lo = std::max(lo, static_cast<long>(std::floor((-o.max_offset_s - base) / dtc)));
        hi = std::min(hi, static_cast<long>(std::ceil((o.max_offset_s - base) / dtc)));
    }
    std::vector<long> others;
    const auto [kc, rc] = coarse_lag(a.v, b.v, lo, hi, min_c, base, dtc, others);
    for (long k : others) other_peaks.push_back(base + k * dtc);
    if (rc < -1) throw std::invalid_argument("no offset leaves the two series overlapping by half the shorter one");
    // Fine: +-2 coarse steps at the full step, then a parabola through the peak.
    const Grid fa = grid_of(ours, dt), fb = grid_of(ref, dt);
    const long min_f = std::max(10L, static_cast<long>(0.5 * shorter / dt) - 2 * static_cast<long>(dtc / dt) - 2);
    const double centre = kc * dtc / dt;  // both grids start where the coarse ones do
    const long span = static_cast<long>(std::ceil(2 * dtc / dt)) + 1;
    const long c0 = std::lround(centre);
    const auto [kf, rf] = best_lag(fa.v, fb.v, c0 - span, c0 + span, min_f);
    double frac = 0;
    const double rm = lag_correlation(fa.v, fb.v, kf - 1, min_f), rp = lag_correlation(fa.v, fb.v, kf + 1, min_f);
    if (!std::isnan(rm) && !std::isnan(rp)) {
        const double den = rm - 2 * rf + rp;
        if (den < 0) frac = std::clamp(0.5 * (rm - rp) / den, -0.5, 0.5);
    }
    return {base + (kf + frac) * dt, rf};
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
    const double n = static_cast<double>(a.size());
    const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
    return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : kNaN;
}

void agreement_figures(CompareResult& r) {
    const std::size_t n = r.t_s.size();
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double d = r.ours_deg[i] - r.ref_deg[i];
        sum += d, sum2 += d * d;
        if (std::abs(d) > r.max_abs_diff_deg) r.max_abs_diff_deg = std::abs(d), r.max_diff_t_s = r.t_s[i];
    }
    r.bias_deg = sum / n;
    r.rmse_deg = std::sqrt(sum2 / n);
    double ss = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double e = r.ours_deg[i] - r.ref_deg[i] - r.bias_deg;
        ss += e * e;
    }
    r.sd_deg = n > 1 ? std::sqrt(ss / (n - 1)) : 0;
    r.loa_low_deg = r.bias_deg - 1.96 * r.sd_deg;
    r.loa_high_deg = r.bias_deg + 1.96 * r.sd_deg;
    r.correlation = pearson(r.ours_deg, r.ref_deg);
}

}  // namespace

CompareResult compare_series(const AngleSeries& ours, const AngleSeries& ref, const CompareOptions& o) {
    if (ours.size() < 2 || ref.size() < 2) throw std::invalid_argument("each series needs at least 2 samples");
    CompareResult r;
    r.step_s = o.step_s > 0 ? o.step_s : std::min(median_interval(ours), median_interval(ref));
    if (!(r.step_s > 0)) throw std::invalid_argument("the series have no time step");
    if (o.offset_s) {
        r.offset_s = *o.offset_s;
    } else {
        auto [off, peak] = search_offset(ours, ref, r.step_s, o, r.other_peaks_s);
        r.offset_s = off;
        r.offset_correlation = peak;
        r.offset_searched = true;
    }
    const double t0 = std::max(ours.t_s.front(), ref.t_s.front() + r.offset_s);
    const double t1 = std::min(ours.t_s.back(), ref.t_s.back() + r.offset_s);
    // Common times (OURS clock): a uniform grid when a step is given, else
    // the samples of the coarser series (the finer one is interpolated).
    std::vector<double> times;
    if (o.step_s > 0) {
        for (double t = t0; t <= t1 + 1e-9; t = t0 + static_cast<double>(times.size()) * o.step_s) times.push_back(t);
    } else if (median_interval(ref) >= median_interval(ours)) {
        r.step_s = median_interval(ref);
        for (double t : ref.t_s)
            if (t + r.offset_s >= t0 - 1e-9 && t + r.offset_s <= t1 + 1e-9) times.push_back(t + r.offset_s);
    } else {
        r.step_s = median_interval(ours);
        for (double t : ours.t_s)
            if (t >= t0 - 1e-9 && t <= t1 + 1e-9) times.push_back(t);
    }
    std::vector<double> shifted(times);
    for (double& t : shifted) t -= r.offset_s;
    const std::vector<double> a = values_at(ours, times), b = values_at(ref, shifted);
    for (std::size_t i = 0; i < times.size(); ++i)
        if (!std::isnan(a[i]) && !std::isnan(b[i])) {
            r.t_s.push_back(times[i]);
            r.ours_deg.push_back(a[i]);
            r.ref_deg.push_back(b[i]);
        }
    r.samples = static_cast<int>(r.t_s.size());
    if (r.samples < 10) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "the series overlap in %d common samples at offset %.4f s (at least 10 are needed)", r.samples,
                      r.offset_s);
        throw std::invalid_argument(buf);
    }
    r.t_first_s = r.t_s.front();
    r.t_last_s = r.t_s.back();
    agreement_figures(r);
    if (!r.offset_searched) r.offset_correlation = r.correlation;
    return r;
}

namespace {
std::string peaks_note(const CompareResult& r) {
    if (r.other_peaks_s.empty()) return "";
    std::string s = "note:        the correlation peaks as high at offset";
    char buf[32];
    for (std::size_t i = 0; i < r.other_peaks_s.size() && i < 6; ++i) {
        std::snprintf(buf, sizeof buf, "%s %+.3f s", i ? "," : "", r.other_peaks_s[i]);
        s += buf;
    }
    return s + (r.other_peaks_s.size() > 6 ? ", ..." : "") +
           " (a repeated movement); the one nearest to 0 was taken (--offset or --max-offset decide)\n";
}
}  // namespace

std::string compare_text(const CompareResult& r, const AngleSeries& ours, const AngleSeries& ref) {
    char buf[2048];
    std::snprintf(buf, sizeof buf,
                  "ours:        %s (%s, %d samples)\n"
                  "reference:   %s (%s, %d samples%s)\n"
                  "offset:      %+.4f s (%s; reference time + offset = ours time), r at offset %.4f\n"
                  "common:      %d samples every %.4f s, %.3f .. %.3f s of ours\n"
                  "bias:        %+.3f deg (mean of ours - reference)\n"
                  "sd:          %.3f deg\n"
                  "rmse:        %.3f deg\n"
                  "max diff:    %.3f deg at %.3f s\n"
                  "correlation: %.4f (Pearson r)\n"
                  "agreement:   %+.3f .. %+.3f deg (Bland-Altman limits, bias -/+ 1.96 sd)\n%s",
                  ours.label.c_str(), ours.source.c_str(), ours.size(), ref.label.c_str(), ref.source.c_str(),
                  ref.size(),
                  ref.skipped_rows ? (", " + std::to_string(ref.skipped_rows) + " rows skipped").c_str() : "",
                  r.offset_s, r.offset_searched ? "cross-correlation" : "given", r.offset_correlation, r.samples,
                  r.step_s, r.t_first_s, r.t_last_s, r.bias_deg, r.sd_deg, r.rmse_deg, r.max_abs_diff_deg,
                  r.max_diff_t_s, r.correlation, r.loa_low_deg, r.loa_high_deg, peaks_note(r).c_str());
    return buf;
}

std::string compare_json(const CompareResult& r, const AngleSeries& ours, const AngleSeries& ref) {
    nlohmann::ordered_json j;
    j["ours"] = {{"file", ours.source}, {"series", ours.label}, {"samples", ours.size()}};
    j["reference"] = {
        {"file", ref.source}, {"series", ref.label}, {"samples", ref.size()}, {"skipped_rows", ref.skipped_rows}};
    j["offset_s"] = r.offset_s;
    j["offset_method"] = r.offset_searched ? "cross-correlation" : "given";
    j["offset_correlation"] = r.offset_correlation;
    j["other_peaks_s"] = r.other_peaks_s;
    j["step_s"] = r.step_s;
    j["samples"] = r.samples;
    j["overlap_s"] = {r.t_first_s, r.t_last_s};
    j["bias_deg"] = r.bias_deg;
    j["sd_deg"] = r.sd_deg;
    j["rmse_deg"] = r.rmse_deg;
    j["max_abs_diff_deg"] = r.max_abs_diff_deg;
    j["max_diff_time_s"] = r.max_diff_t_s;
    j["correlation"] = r.correlation;
    j["limits_of_agreement_deg"] = {r.loa_low_deg, r.loa_high_deg};
    return j.dump(2) + "\n";
}

}  // namespace rosemotion::report
