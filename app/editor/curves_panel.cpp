#include "editor/curves_panel.hpp"
#include "editor/damage.hpp"
#include "editor/theme.hpp"

#include "util/io_util.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rosemotion::editor {

namespace {

constexpr ImU32 kCurveColours[] = {
    palette::rgba(77, 148, 255),  palette::rgba(240, 110, 90),  palette::rgba(96, 200, 130),
    palette::rgba(220, 170, 60),  palette::rgba(180, 120, 230), palette::rgba(80, 200, 210),
    palette::rgba(230, 120, 180), palette::rgba(170, 180, 90),
};
ImU32 colour(std::size_t i) { return kCurveColours[i % (sizeof kCurveColours / sizeof kCurveColours[0])]; }
ImU32 with_alpha(ImU32 c, unsigned alpha) {
    return (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(alpha) << IM_COL32_A_SHIFT);
}

// A "nice" step (1, 2, 5 x 10^k) so that `span` holds about `n` steps.
double nice_step(double span, double n) {
    const double raw = span / std::max(1.0, n);
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

std::string number(double v, double step) {
    char b[32];
    if (step >= 1)
        std::snprintf(b, sizeof b, "%.0f", v);
    else if (step >= 0.1)
        std::snprintf(b, sizeof b, "%.1f", v);
    else
        std::snprintf(b, sizeof b, "%.2f", v);
    return std::string(b) == "-0" ? "0" : b;
}

const char* kReferenceNames[] = {"First frame", "AnyBody horizontal", "AnyBody vertical"};

}  // namespace

bool curve_picker(const char* popup_id, std::vector<CurveKey>& curves, HandType side) {
    bool changed = false;
    if (ImGui::Button("Joints\xE2\x80\xA6")) ImGui::OpenPopup(popup_id);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Choose the joints and axes to plot");
    if (!ImGui::BeginPopup(popup_id)) return false;
    const auto& names = hand_node_names(side);
    if (ImGui::BeginTable("##pick", 4, ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg)) {
        for (int node = 1; node < kHandNodes; ++node) {
            const std::string& name = names[static_cast<std::size_t>(node)];
            if (name.size() > 4 && name.compare(name.size() - 4, 4, "_Nub") == 0) continue;
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::TextUnformatted(name.c_str());
            for (int axis = 0; axis < 3; ++axis) {
                ImGui::TableSetColumnIndex(axis + 1);
                const CurveKey k{node, axis};
                auto it = std::find(curves.begin(), curves.end(), k);
                bool on = it != curves.end();
                ImGui::PushID(node * 3 + axis);
                if (ImGui::Checkbox(AngleModel::axis_name(axis), &on)) {
                    if (on)
                        curves.push_back(k);
                    else
                        curves.erase(it);
                    changed = true;
                }
                ImGui::PopID();
            }
        }
        ImGui::EndTable();
    }
    ImGui::EndPopup();
    return changed;
}

int CurvesPanel::node_named(const std::string& suffix) {
    const auto& names = hand_node_names(HandType::Right);
    for (int i = 0; i < kHandNodes; ++i)
        if (names[static_cast<std::size_t>(i)] == "Right" + suffix) return i;
    return -1;
}

CurvesPanel::CurvesPanel() {
    for (const char* n : {"HandIndex2", "HandMiddle2", "HandThumb2", "Hand"}) {
        const int node = node_named(n);
        if (node >= 0) curves.push_back({node, 0});
    }
    const int ring = node_named("HandRing2");
    if (ring >= 0) curves.push_back({ring, 0});
}

std::string CurvesPanel::label(const AngleModel& model, CurveKey k) {
    std::string n = model.node_name(k.node);
    for (const char* side : {"Right", "Left"})
        if (n.rfind(side, 0) == 0) n = n.substr(std::char_traits<char>::length(side));
    if (n.rfind("Hand", 0) == 0 && n.size() > 4) n = n.substr(4);  // "HandIndex2" -> "Index2"
    if (n == "Hand") n = "Wrist";
    if (!n.empty() && std::isdigit(static_cast<unsigned char>(n.back()))) n.insert(n.size() - 1, " ");
    return n + " \xC2\xB7 " + AngleModel::axis_name(k.axis);
}

void CurvesPanel::draw_filter_popup() {
    if (!ImGui::BeginPopup("##filter-settings")) return;
    ImGui::TextUnformatted("Filtered curves");
    ImGui::TextDisabled("The clip conditioned as the export's signal options do (the same settings)");
    ImGui::Separator();
    ImGui::PushItemWidth(ImGui::GetFontSize() * 15);
    signal_fields(*filter_form);
    ImGui::PopItemWidth();
    ImGui::EndPopup();
}

void CurvesPanel::draw_toolbar(AngleModel* model) {
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("Curves");
    if (!model || !model->available()) return;
    ImGui::SameLine(0, 18);
    int ref = static_cast<int>(model->options().reference);
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 10);
    if (ImGui::Combo("##reference", &ref, kReferenceNames, 3)) model->set_reference(static_cast<ReferenceMode>(ref));
    {
        const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
        ref_combo_ = {a.x, a.y, b.x - a.x, b.y - a.y};
        const ImGuiStyle& st = ImGui::GetStyle();
        item_pad_ = st.PopupBorderSize + st.WindowPadding.y;
        item_h_ = ImGui::GetFontSize() + st.ItemSpacing.y;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Reference pose of the angles (re-solves at once)");
    ImGui::SameLine();
    int hand = model->options().hand == HandType::Left ? 0 : 1;
    const char* hands[] = {"Left hand", "Right hand"};
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 7);
    if (ImGui::Combo("##hand", &hand, hands, 2)) model->set_hand(hand == 0 ? HandType::Left : HandType::Right);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Which hand is solved");
    ImGui::SameLine();
    bool anybody = model->anybody_values();
    if (ImGui::Checkbox("AnyBody values", &anybody)) model->set_anybody_values(anybody);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Show the values as written into the AnyBody files\n(fingers and wrist negated, elbow "
            "pronation = 95 + Z, 2 decimals)");
    ImGui::SameLine();
    curve_picker("##curve-pick", curves, model->options().hand);
    ImGui::SameLine();
    if (ImGui::Checkbox("Filtered", &show_filtered) && show_filtered && filter_form->filter == 0)
        filter_form->filter = 1;  // Butterworth at the form's cutoff
    {
        const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
        filtered_toggle_ = {a.x, a.y, b.x - a.x, b.y - a.y};
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Also draw the curves of the clip resampled / gap-filled / low-pass filtered (zero lag),\n"
            "solid over the raw ones; the settings are the export panel's signal options");
    ImGui::SameLine(0, 2);
    if (ImGui::ArrowButton("##filter-open", ImGuiDir_Down)) ImGui::OpenPopup("##filter-settings");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Filter settings (cutoff, order, resampling, gap filling)");
    draw_filter_popup();
    ImGui::SameLine();
    if (ImGui::Button("ROM")) rom_open = !rom_open;
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Range of motion: min, max and range of each curve over the in/out range\n(of the filtered curves when "
            "they are shown)");
    if (model->solving()) {
        ImGui::SameLine(0, 16);
        ImGui::TextDisabled("solving the new range\xE2\x80\xA6");
    }
    // Why the wrist and elbow have gaps (the rule of the CLI's CSV and the exports).
    const bool arm_curve =
        std::any_of(curves.begin(), curves.end(), [](CurveKey k) { return k.node == 1 || k.node == 2; });
    if (arm_curve && model->unmeasured_frames() > 0) {
        ImGui::SameLine(0, 16);
        ImGui::TextColored(ImVec4(0.86f, 0.67f, 0.24f, 1), "Wrist, elbow: no arm data");
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip(
                "The recording has no arm data in %d frames: the wrist and elbow angles are not\n"
                "measured there, so their curves have gaps, as the CSV export leaves those cells empty\n"
                "(rosemotion convert --arm-estimate identity writes the original program's estimate).",
                model->unmeasured_frames());
    }
}

// Consecutive accepted frames f-1, f are joined by the curve unless the
// hand was lost between them (a time gap) or a cut lies between them.
bool CurvesPanel::joined(const AngleModel& m, int f, double gap_s) const {
    const double ta = m.time_s(f - 1), tb = m.time_s(f);
    if (tb - ta > gap_s) return false;
    for (double c : cuts_s_)
        if (c > ta && c < tb) return false;
    return true;
}

void CurvesPanel::update_envelope(Envelope& env, const AngleModel& m, const TimelineGeometry& g, double gap_s) {
    if (env.generation == m.generation() && env.x0 == g.x0 && env.x1 == g.x1 && env.t0 == g.t0 && env.t1 == g.t1 &&
        env.gap_s == gap_s && env.curves == curves && env.cuts == cuts_s_)
        return;
    ++envelope_builds_;
    env = {m.generation(), g.x0, g.x1, g.t0, g.t1, gap_s, curves, cuts_s_, 1e300, -1e300, {}, {}};
    for (const CurveKey& k : curves) {
        double a, b;
        m.min_max(k, 0, m.frames(), a, b);
        if (a <= b) env.lo = std::min(env.lo, a), env.hi = std::max(env.hi, b);
    }
    const std::vector<double>& times = m.times();
    auto frame_at = [&](double t) {
        return static_cast<int>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
    };
    const int columns = std::max(0, static_cast<int>(g.x1 - g.x0));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const CurveKey& k : curves) {
        std::vector<float> lo(static_cast<std::size_t>(columns), nan), hi(static_cast<std::size_t>(columns), nan);
        int f = frame_at(g.t0);
        for (int c = 0; c < columns; ++c) {
            const int f_end = frame_at(g.time_at(g.x0 + static_cast<float>(c + 1)));
            if (f_end <= f) continue;
            double a, b;
            m.min_max(k, f, f_end, a, b);
            // Joined to the previous column's last sample.
            if (f > 0 && joined(m, f, gap_s) && m.measured(f - 1, k)) {
                const double p = m.value(f - 1, k);
                a = std::min(a, p), b = std::max(b, p);
            }
            if (a <= b)
                lo[static_cast<std::size_t>(c)] = static_cast<float>(a),
                hi[static_cast<std::size_t>(c)] = static_cast<float>(b);
            f = f_end;
        }
        env.a.push_back(std::move(lo));
        env.b.push_back(std::move(hi));
    }
}

// Zoomed in (fewer frames than pixel columns): lines through the samples,
// broken where the hand was lost, at cuts and where a value is not
// measured. Else the cached envelope: min..max per pixel column.
void CurvesPanel::draw_curve_lines(ImDrawList* dl, const AngleModel& m, const Envelope& env, const TimelineGeometry& g,
                                   double gap_s, float top, float bottom, unsigned alpha, float thickness) {
    const std::vector<double>& times = m.times();
    auto frame_at = [&](double t) {
        return static_cast<int>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
    };
    auto y_of = [&](double v) { return bottom - static_cast<float>((v - y0_) / (y1_ - y0_)) * (bottom - top); };
    const int fa = std::max(0, frame_at(g.t0) - 1), fb = std::min(m.frames(), frame_at(g.t1) + 1);
    const int columns = static_cast<int>(g.x1 - g.x0);
    for (std::size_t ci = 0; ci < curves.size(); ++ci) {
        const CurveKey k = curves[ci];
        const ImU32 col = with_alpha(colour(ci), alpha);
        if (fb - fa <= columns) {
            std::vector<ImVec2> pts;
            auto flush = [&] {
                if (pts.size() > 1) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), col, 0, thickness);
                pts.clear();
            };
            for (int f = fa; f < fb; ++f) {
                if (!m.measured(f, k)) {
                    flush();
                    continue;
                }
                if (!pts.empty() && !joined(m, f, gap_s)) flush();
                pts.push_back(ImVec2(g.x_of(times[static_cast<std::size_t>(f)]), y_of(m.value(f, k))));
            }
            flush();
            continue;
        }
        const std::vector<float>& a = env.a[ci];
        const std::vector<float>& b = env.b[ci];
        const float half = thickness * 0.5f;
        for (std::size_t c = 0; c < a.size(); ++c) {
            if (std::isnan(a[c])) continue;
            const float x = g.x0 + static_cast<float>(c) + 0.5f;
            dl->AddRectFilled(ImVec2(x - half, y_of(b[c]) - half), ImVec2(x + half, y_of(a[c]) + half), col);
        }
    }
}

// 0 top right, 1 top left, 2 bottom right, 3 bottom left: the corner of
// the plot where a w x h legend box covers the fewest pixels of the shown
// curves (sampled every 3 pixel columns; ties keep the first, top right).
int CurvesPanel::best_corner(const AngleModel& m, const TimelineGeometry& g, float w, float h, float top,
                             float bottom) const {
    const std::vector<double>& times = m.times();
    if (times.empty()) return 0;
    auto frame_at = [&](double t) {
        return static_cast<int>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
    };
    auto y_of = [&](double v) { return bottom - static_cast<float>((v - y0_) / (y1_ - y0_)) * (bottom - top); };
    int best = 0;
    double best_cover = 1e300;
    for (int corner = 0; corner < 4; ++corner) {
        const bool right = corner == 0 || corner == 2, upper = corner < 2;
        const float bx0 = right ? g.x1 - 8 - w : g.x0 + 8, by0 = upper ? top + 3 : bottom - 3 - h;
        double cover = 0;
        for (float x = bx0; x < bx0 + w; x += 3) {
            // The samples within the column (none outside the solved frames).
            const int f0 = frame_at(g.time_at(x)), f1 = std::min(m.frames(), frame_at(g.time_at(x + 3)));
            if (f1 <= f0) continue;
            for (const CurveKey& k : curves) {
                double lo, hi;
                m.min_max(k, f0, f1, lo, hi);
                if (lo > hi) continue;
                const float ya = std::max(by0, y_of(hi)) - 1, yb = std::min(by0 + h, y_of(lo)) + 1;
                if (yb > ya) cover += yb - ya;
            }
        }
        if (cover < best_cover - 0.5) best_cover = cover, best = corner;
    }
    return best;
}

// The plot: grid with degree and second labels, the curves (envelope per
// pixel column, or lines when zoomed in), the playhead, the legend. Over
// 100 lines: one drawing pass whose parts share the same mappings.
void CurvesPanel::draw_plot(AngleModel& m, const AngleModel* filtered, const MotionSource& source, Transport& transport,
                            const TimelineGeometry& g, double in_s, double out_s) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float font = ImGui::GetFontSize();
    const ImVec2 cur = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float x0 = g.x0, x1 = g.x1;
    const float top = cur.y + 4, bottom = cur.y + avail.y - std::round(font * 1.3f);
    plot_ = {x0, top, x1 - x0, std::max(1.0f, bottom - top)};
    const float ph = bottom - top;
    // Scrub: press or drag in the plot.
    auto scrub_button = [&] {
        ImGui::SetCursorScreenPos(ImVec2(x0, top));
        ImGui::InvisibleButton("##curves-plot", ImVec2(std::max(1.0f, x1 - x0), std::max(1.0f, ph)));
        scrubbing_ = ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left);
        if (scrubbing_) {
            const double t = std::clamp(g.time_at(ImGui::GetIO().MousePos.x), g.t0, g.t1);
            transport.seek_frame(source.nearest_frame(t), source);
        }
    };
    auto playhead_line = [&] {
        const float px = std::round(g.x_of(transport.time_s())) + 0.5f;
        dl->AddLine(ImVec2(px, top), ImVec2(px, bottom), palette::kPlayhead, 2);
        return px;
    };
    // A take long enough to be solved in the background: while a new solve
    // runs (after a cut, an undo, a new in/out range) the plot as it was
    // drawn last is drawn again, unchanged, so it costs neither the
    // envelope of the old solve on the new time axis nor drawing that part
    // of the window again; only the playhead moves. Once the view is zoomed
    // or panned meanwhile, the old solve is drawn on the new axis instead.
    const bool keep = source.frames() > static_cast<int>(AngleModel::kBackgroundFrames);
    const std::array<float, 4> plot_key{x0, x1, top, bottom};
    if (keep && m.solving() && !kept_.empty() && plot_key == kept_key_ && curves == kept_curves_ &&
        (!frozen_ || (g.t0 == frozen_t0_ && g.t1 == frozen_t1_))) {
        if (!frozen_) frozen_ = true, frozen_t0_ = g.t0, frozen_t1_ = g.t1;
        kept_.replay(*dl);
        dl->PushClipRect(ImVec2(x0, top), ImVec2(x1, bottom), true);
        playhead_line();
        dl->PopClipRect();
        kept_legend_.replay(*dl);
        scrub_button();
        return;
    }
    frozen_ = false;
    if (keep) {
        kept_.begin(*dl);
    } else {
        kept_.clear();
        kept_legend_.clear();
    }
    dl->AddRectFilled(ImVec2(x0, top), ImVec2(x1, bottom), palette::kTrack, 4);
    if (!m.solved() || curves.empty()) {
        const char* msg = !m.error().empty() ? m.error().c_str() : "Choose joints to plot (Joints\xE2\x80\xA6)";
        dl->AddText(ImVec2(x0 + 12, top + 10), palette::kTextDim, msg);
        kept_.clear();
        kept_legend_.clear();
        return;
    }
    // y range: all shown curves over the whole solve (stable while panning).
    const double gap_s = std::max(0.25, 10 * source.mean_interval_s());
    update_envelope(env_, m, g, gap_s);
    if (filtered && filtered->solved()) {
        update_envelope(env_filtered_, *filtered, g, gap_s);
    } else {
        filtered = nullptr;
        env_filtered_.generation = -1;
    }
    double lo = env_.lo, hi = env_.hi;
    if (filtered) lo = std::min(lo, env_filtered_.lo), hi = std::max(hi, env_filtered_.hi);
    if (lo > hi) lo = -1, hi = 1;  // nothing measured in any shown curve
    if (hi - lo < 1) lo -= 0.5, hi += 0.5;
    const double pad = (hi - lo) * 0.08;
    y0_ = lo - pad, y1_ = hi + pad;
    auto y_of = [&](double v) { return bottom - static_cast<float>((v - y0_) / (y1_ - y0_)) * ph; };

    // Grid and labels: degrees left of the plot, seconds under it.
    const double ystep = nice_step(y1_ - y0_, std::max(2.0, ph / (font * 2.2)));
    for (double v = std::ceil(y0_ / ystep) * ystep; v <= y1_; v += ystep) {
        const float y = std::round(y_of(v)) + 0.5f;
        dl->AddLine(ImVec2(x0, y), ImVec2(x1, y),
                    std::abs(v) < ystep * 1e-6 ? palette::rgba(90, 95, 105) : palette::rgba(48, 51, 58));
        const std::string t = number(v, ystep) + "\xC2\xB0";
        const float tw = ImGui::CalcTextSize(t.c_str()).x;
        dl->AddText(ImVec2(x0 - tw - 8, y - font * 0.5f), palette::kTextDim, t.c_str());
    }
    dl->AddText(ImVec2(cur.x, top), palette::kText, m.anybody_values() ? "AnyBody (\xC2\xB0)" : "Angle (\xC2\xB0)");
    const double px_per_s = (x1 - x0) / std::max(1e-9, g.t1 - g.t0);
    const double tstep = nice_step(std::max(1e-6, g.t1 - g.t0), (x1 - x0) / (font * 6));
    for (double t = std::ceil(g.t0 / tstep) * tstep; t <= g.t1 + 1e-9; t += tstep) {
        const float x = std::round(g.x_of(t)) + 0.5f;
        dl->AddLine(ImVec2(x, top), ImVec2(x, bottom), palette::rgba(44, 47, 54));
        const std::string s = number(t, tstep) + " s";
        dl->AddText(ImVec2(x - ImGui::CalcTextSize(s.c_str()).x * 0.5f, bottom + 2), palette::kTextDim, s.c_str());
    }
    (void)px_per_s;

    // Curves, then the cut points as on the timeline (dashed).
    dl->PushClipRect(ImVec2(x0, top), ImVec2(x1, bottom), true);
    // Under filtered curves the raw ones are dimmed.
    draw_curve_lines(dl, m, env_, g, gap_s, top, bottom, filtered ? 95u : 255u, 1.6f);
    if (filtered) draw_curve_lines(dl, *filtered, env_filtered_, g, gap_s, top, bottom, 255u, 2.0f);
    for (double c : cuts_s_) {
        const float x = std::round(g.x_of(c)) + 0.5f;
        for (float y = top; y < bottom; y += 6)
            dl->AddLine(ImVec2(x, y), ImVec2(x, std::min(y + 3, bottom)), palette::rgba(235, 110, 90), 1.5f);
    }
    // Outside in/out (not solved, not exported): dimmed as on the timeline.
    if (in_s > g.t0) dl->AddRectFilled(ImVec2(x0, top), ImVec2(g.x_of(in_s), bottom), palette::rgba(10, 11, 13, 130));
    if (out_s < g.t1) dl->AddRectFilled(ImVec2(g.x_of(out_s), top), ImVec2(x1, bottom), palette::rgba(10, 11, 13, 130));
    // Playhead, with a dot on each curve at the shown frame.
    // The plot but its playhead changes only with the envelope, the y range,
    // the in/out range and the filtered curves: kept again only then (not
    // in every frame while playing).
    const std::array<double, 8> drawn_key{
        static_cast<double>(envelope_builds_), y0_, y1_, in_s, out_s, g.t0, g.t1, filtered ? 1.0 : 0.0};
    if (keep && (drawn_key != kept_drawn_ || kept_.empty() || plot_key != kept_key_ || curves != kept_curves_)) {
        kept_.end(*dl);
        kept_drawn_ = drawn_key;
    }
    const float px = playhead_line();
    // The frame shown at the playhead of a model (-1: none near it).
    auto frame_near = [&](const AngleModel& am) {
        const std::vector<double>& ts = am.times();
        const auto it = std::lower_bound(ts.begin(), ts.end(), transport.time_s() + 1e-9);
        const int f = std::min(am.frames() - 1, std::max(0, static_cast<int>(it - ts.begin()) - 1));
        return std::abs(ts[static_cast<std::size_t>(f)] - transport.time_s()) <= gap_s ? f : -1;
    };
    const int fcur = std::max(0, frame_near(m));
    const bool near = frame_near(m) >= 0;
    const int ffil = filtered ? frame_near(*filtered) : -1;
    const AngleModel* dot_model = filtered ? filtered : &m;
    const int fdot = filtered ? ffil : near ? fcur : -1;
    if (fdot >= 0)
        for (std::size_t ci = 0; ci < curves.size(); ++ci)
            if (dot_model->measured(fdot, curves[ci]))
                dl->AddCircleFilled(ImVec2(px, y_of(dot_model->value(fdot, curves[ci]))), 3.5f, colour(ci));
    dl->PopClipRect();

    // Legend, top right: swatch, name, value at the playhead.
    if (keep) kept_legend_.begin(*dl);
    float lw = 0;
    std::vector<std::string> texts;
    // "  12.34°" of a model's frame f (-1: no frame near the playhead).
    auto value_text = [](const AngleModel& am, int f, CurveKey k) {
        char v[48];
        double val = f >= 0 ? am.value(f, k) : 0.0;
        if (std::abs(val) < 0.005) val = 0;  // no "-0.00"
        if (f >= 0 && !am.measured(f, k))
            std::snprintf(v, sizeof v, "  not measured");
        else
            std::snprintf(v, sizeof v, f >= 0 ? "  %7.2f\xC2\xB0" : "       \xE2\x80\x93", val);
        return std::string(v);
    };
    for (const CurveKey& k : curves) {
        // Filtered: its value, then the raw one (once when neither is measured).
        const std::string raw = value_text(m, near ? fcur : -1, k);
        std::string text = label(m, k);
        if (filtered) {
            const std::string fil = value_text(*filtered, ffil, k);
            text += fil == raw && raw == "  not measured" ? raw : fil + "  raw" + raw;
        } else {
            text += raw;
        }
        texts.push_back(std::move(text));
        lw = std::max(lw, ImGui::CalcTextSize(texts.back().c_str()).x);
    }
    const float note_w = legend_note_.empty() ? 0 : ImGui::CalcTextSize(legend_note_.c_str()).x - 20;
    lw = std::max(lw, std::min(note_w, (x1 - x0) * 0.6f - 42));
    const float row = font + 3, box_w = lw + 42;
    const float note_h = legend_note_.empty() ? 0 : row;
    const float box_h = row * static_cast<float>(texts.size()) + 8 + note_h;
    // The corner where the curves least pass under the box (kept until the
    // curves, the time axis or the plot's size change).
    const std::array<long, 4> key{envelope_builds_, static_cast<long>(top), static_cast<long>(bottom),
                                  static_cast<long>(box_w)};
    if (key != legend_key_) {
        legend_key_ = key;
        legend_corner_ = best_corner(m, g, box_w, box_h, top, bottom);
    }
    const bool right = legend_corner_ == 0 || legend_corner_ == 2, upper = legend_corner_ < 2;
    const float bx0 = right ? x1 - 8 - box_w : x0 + 8, by0 = upper ? top + 3 : bottom - 3 - box_h;
    const float lx = bx0 + 8, ly = by0 + 5 + note_h;
    dl->AddRectFilled(ImVec2(bx0, by0), ImVec2(bx0 + box_w, by0 + box_h), palette::rgba(20, 21, 25, 215), 4);
    if (!legend_note_.empty()) {
        dl->PushClipRect(ImVec2(bx0, by0), ImVec2(bx0 + box_w - 6, by0 + box_h), true);
        dl->AddText(ImVec2(lx, by0 + 5), legend_note_colour_, legend_note_.c_str());
        dl->PopClipRect();
    }
    for (std::size_t i = 0; i < texts.size(); ++i) {
        const float y = ly + row * static_cast<float>(i);
        dl->AddRectFilled(ImVec2(lx, y + font * 0.45f), ImVec2(lx + 14, y + font * 0.45f + 3), colour(i), 1);
        dl->AddText(ImVec2(lx + 20, y), palette::kText, texts[i].c_str());
    }

    if (keep) {
        kept_legend_.end(*dl);
        kept_key_ = plot_key;
        kept_curves_ = curves;
    }
    scrub_button();
}

void CurvesPanel::draw(const LayoutRects::Rect& r, AngleModel* model, const MotionSource& source, Transport& transport,
                       const TimelineGeometry& g, double in_s, double out_s, const std::vector<double>& cuts_s,
                       const ConditionedAngles* conditioned) {
    cuts_s_ = cuts_s;
    ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
    ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImGui::ColorConvertU32ToFloat4(palette::kWindow));
    ImGui::Begin("Curves", nullptr,
                 ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                     ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                     ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollbar |
                     ImGuiWindowFlags_NoScrollWithMouse);
    ImGui::PopStyleColor();
    ImGui::GetWindowDrawList()->AddLine(ImVec2(r.x, r.y), ImVec2(r.x + r.w, r.y), palette::kBorder);
    draw_toolbar(model);
    // The filtered curves' state: the legend's first line.
    legend_note_.clear();
    if (show_filtered && conditioned) {
        legend_note_colour_ = palette::kTextDim;
        if (!conditioned->error().empty()) {
            legend_note_ = "Filter: " + conditioned->error();
            legend_note_colour_ = palette::rgba(235, 115, 97);
        } else if (conditioned->running()) {
            legend_note_ = "Filtering\xE2\x80\xA6";
        } else if (conditioned->model()) {
            legend_note_ = "Filtered: " + conditioned->summary();
        }
    }
    const AngleModel* filtered = show_filtered && conditioned ? conditioned->model().get() : nullptr;
    if (model && model->available())
        draw_plot(*model, filtered, source, transport, g, in_s, out_s);
    else
        ImGui::TextDisabled("Joint-angle curves need a Leap recording or take.");
    ImGui::End();
    if (rom_open) {
        if (filtered && filtered->solved())
            draw_rom(filtered, "filtered: " + conditioned->summary());
        else
            draw_rom(model);
    }
}

void CurvesPanel::draw_rom(const AngleModel* model, const std::string& what) {
    ImGui::SetNextWindowSize(ImVec2(440, 360), ImGuiCond_Appearing);
    if (!ImGui::Begin("Range of motion", &rom_open, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
        ImGui::End();
        return;
    }
    if (!model || !model->solved()) {
        ImGui::TextDisabled("No solved angles.");
        ImGui::End();
        return;
    }
    ImGui::TextDisabled("%d frames of the in/out range, %s reference%s", model->frames(),
                        to_string(model->options().reference), model->anybody_values() ? ", AnyBody values" : "");
    if (!what.empty()) ImGui::TextDisabled("%s", what.c_str());
    if (ImGui::Button("Copy")) ImGui::SetClipboardText(model->rom_csv(curves).c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Copy the table as CSV");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
    ImGui::InputText("##rom-path", rom_path_, sizeof rom_path_);
    ImGui::SameLine();
    if (ImGui::Button("Save CSV")) {
        try {
            write_file_atomic(rom_path_, model->rom_csv(curves));
            rom_message_ = std::string("Saved ") + rom_path_;
        } catch (const std::exception& e) {
            rom_message_ = e.what();
        }
    }
    if (!rom_message_.empty()) ImGui::TextWrapped("%s", rom_message_.c_str());
    if (ImGui::BeginTable("##rom", 5,
                          ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_ScrollY)) {
        ImGui::TableSetupColumn("Joint");
        ImGui::TableSetupColumn("Axis");
        ImGui::TableSetupColumn("Min \xC2\xB0");
        ImGui::TableSetupColumn("Max \xC2\xB0");
        ImGui::TableSetupColumn("Range \xC2\xB0");
        ImGui::TableHeadersRow();
        for (const RomRow& r : model->rom(curves)) {
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::TextUnformatted(model->node_name(r.key.node).c_str());
            ImGui::TableSetColumnIndex(1);
            ImGui::TextUnformatted(AngleModel::axis_name(r.key.axis));
            ImGui::TableSetColumnIndex(2);
            ImGui::Text("%.2f", r.min);
            ImGui::TableSetColumnIndex(3);
            ImGui::Text("%.2f", r.max);
            ImGui::TableSetColumnIndex(4);
            ImGui::Text("%.2f", r.range());
        }
        ImGui::EndTable();
    }
    ImGui::End();
}

}  // namespace rosemotion::editor
