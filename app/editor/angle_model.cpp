#include "editor/angle_model.hpp"

#include "util/error.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rosemotion::editor {

namespace {
constexpr int kSlots = kHandNodes * 3;
}

AngleModel::AngleModel(std::string path, std::shared_ptr<const FrameStore> store)
    : path_(std::move(path)), store_(std::move(store)) {
    if (store_) cache_ = TrackCache::build(store_);
}

void AngleModel::set_reference(ReferenceMode mode) {
    if (options_.reference == mode && solved()) return;
    options_.reference = mode;
    solve_in_background(frames_, time_of_);
}

void AngleModel::set_hand(HandType hand) {
    if (options_.hand == hand && solved()) return;
    options_.hand = hand;
    solve_in_background(frames_, time_of_);
}

AngleModel::~AngleModel() {
    if (reaper_.joinable()) reaper_.join();
    retire_job();
    for (auto& j : retired_)
        if (j->thread.joinable()) j->thread.join();
}

// A newer request supersedes the running solve without waiting for it (the
// UI must not block on it); its thread is joined once it has finished.
void AngleModel::retire_job() {
    if (job_) {
        job_->superseded = true;
        retired_.push_back(std::move(job_));
    }
    for (auto it = retired_.begin(); it != retired_.end();) {
        if ((*it)->done) {
            (*it)->thread.join();
            it = retired_.erase(it);
        } else {
            ++it;
        }
    }
}

void AngleModel::solve_in_background(std::vector<int> source_frames, SourceTimeFn time_of) {
    retire_job();
    if (!cache_ || source_frames.size() <= kBackgroundFrames) {
        solve(std::move(source_frames), std::move(time_of));
        return;
    }
    auto job = std::make_unique<Job>();
    job->frames = std::move(source_frames);
    job->time_of = std::move(time_of);
    Job* j = job.get();
    // The thread reads only the (immutable) cache and copies of the options.
    j->thread = std::thread([j, cache = cache_, options = options_] {
        // Below the UI thread (and the software rasteriser's threads): on a
        // machine with few cores a long solve must not delay the frames
        // drawn meanwhile. Linux nice values are per thread; the solver's
        // own helper thread inherits it.
        (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);
        if (!j->superseded) {
            try {
                j->result = rosemotion::solve(*cache, j->frames, options);
            } catch (const InputError& e) {
                j->error = e.what();
            }
        }
        if (!j->superseded) {
            j->measured = measured_of(j->result);
            build_levels(j->result, j->measured, j->levels);
        }
        // A superseded result is never shown: its memory goes back now, on
        // this thread, not in the UI thread's join.
        if (j->superseded) j->result = SolveResult{}, j->levels[0].clear(), j->levels[1].clear();
        j->done = true;
    });
    job_ = std::move(job);
}

bool AngleModel::poll() {
    if (!retired_.empty()) {
        auto it = std::remove_if(retired_.begin(), retired_.end(), [](const std::unique_ptr<Job>& j) {
            if (!j->done) return false;
            j->thread.join();
            return true;
        });
        retired_.erase(it, retired_.end());
    }
    if (!job_ || !job_->done) return false;
    if (job_->thread.joinable()) job_->thread.join();  // wait() may have joined it
    // Swapped, not moved: the job takes the replaced solve away with it.
    std::swap(frames_, job_->frames);
    std::swap(result_, job_->result);
    error_ = std::move(job_->error);
    std::swap(measured_, job_->measured);
    unmeasured_ = static_cast<int>(std::count(measured_.begin(), measured_.end(), 0));
    for (int i = 0; i < 2; ++i) std::swap(levels_[i], job_->levels[i]);
    // Times on the main thread: the mapping reads the clip's file.
    retime(std::move(job_->time_of));
    // Freeing the replaced solve (hundreds of MB for an hour-long take:
    // unmapping costs milliseconds) happens on a thread of its own, not
    // within the UI frame.
    if (reaper_.joinable()) reaper_.join();
    reaper_ = std::thread([old = std::move(job_)]() mutable { old.reset(); });
    return true;
}

void AngleModel::wait() {
    if (job_ && job_->thread.joinable()) job_->thread.join();
    poll();
}

void AngleModel::solve(std::vector<int> source_frames, SourceTimeFn time_of) {
    retire_job();  // a synchronous solve supersedes a background one
    frames_ = std::move(source_frames);
    time_of_ = std::move(time_of);
    result_ = SolveResult{};
    times_.clear();
    error_.clear();
    if (!cache_ || frames_.empty()) {
        rebuild();
        return;
    }
    try {
        result_ = rosemotion::solve(*cache_, frames_, options_);
    } catch (const InputError& e) {
        error_ = e.what();
    }
    retime(time_of_);
    rebuild();
}

void AngleModel::rebuild() {
    measured_ = measured_of(result_);
    unmeasured_ = static_cast<int>(std::count(measured_.begin(), measured_.end(), 0));
    build_levels(result_, measured_, levels_);
    ++generation_;
}

// As angles_of(r, ArmEstimate::NotMeasured) (solve/angles.hpp), without
// copying the angles: the has-arm flag of each accepted frame's cache row.
std::vector<std::uint8_t> AngleModel::measured_of(const SolveResult& r) {
    std::vector<std::uint8_t> out;
    if (!r.track.arm_estimated || !r.track.bases.rows_) return out;
    const HandTrackRows& rows = *r.track.bases.rows_;
    out.resize(static_cast<std::size_t>(r.frames()));
    for (int f = 0; f < r.frames(); ++f)
        out[static_cast<std::size_t>(f)] = rows.cache->has_arm(rows.side, rows.rows[static_cast<std::size_t>(f)]);
    return out;
}

void AngleModel::retime(SourceTimeFn time_of) {
    ++generation_;
    time_of_ = std::move(time_of);
    times_.clear();
    if (!cache_) return;
    const double t0 = cache_->frames() > 0 ? static_cast<double>(cache_->timestamp_us(0)) : 0.0;
    times_.reserve(static_cast<std::size_t>(result_.frames()));
    for (int sf : result_.track.source_frames)
        times_.push_back(time_of_ ? time_of_(sf) : (static_cast<double>(cache_->timestamp_us(sf)) - t0) * 1e-6);
}

int AngleModel::frame_of_source(int source_frame) const {
    const std::vector<int>& sf = result_.track.source_frames;
    // In clip order, which is source order (segments never reorder).
    const auto it = std::lower_bound(sf.begin(), sf.end(), source_frame);
    return it != sf.end() && *it == source_frame ? static_cast<int>(it - sf.begin()) : -1;
}

double AngleModel::value(int f, CurveKey k) const { return value_of(result_, measured_, f, k, anybody_); }

double AngleModel::value_of(const SolveResult& r, const std::vector<std::uint8_t>& measured, int f, CurveKey k,
                            bool anybody) {
    if ((k.node == 1 || k.node == 2) && !measured.empty() && !measured[static_cast<std::size_t>(f)])
        return std::numeric_limits<double>::quiet_NaN();
    const double v = r.angles(f, k.node)[k.axis];
    return anybody ? anybody_value(k, v) : v;
}

double AngleModel::anybody_value(CurveKey k, double v) {
    // docs/anyscript.md (format_interpolation_files): the elbow not negated,
    // pronation = 95 + Z; every other node negated; 2 decimals.
    double a = k.node == 1 ? (k.axis == 2 ? 95 + v : v) : -v;
    a = std::round(a * 100) / 100;
    return a == 0 ? 0.0 : a;
}

// The min/max pyramid: blocks of 16, 256, 4096, 65536 frames, for the
// degrees and for the AnyBody values. One pass over the angles finds each
// first-level block's least and greatest degrees; the AnyBody values are a
// monotonic function of the degrees per node (value_of: a shift or a sign,
// then rounding), so their block extremes are that function of the degree
// extremes (swapped where the sign is negative): the same floats as taking
// value_of of every frame, at a fraction of the cost.
void AngleModel::build_levels(const SolveResult& r, const std::vector<std::uint8_t>& measured,
                              std::vector<Pyramid> (&levels_out)[2]) {
    const int n = r.frames();
    for (auto& levels : levels_out) levels.clear();
    if (n < 16) return;
    constexpr int kFirst = 16;
    const int blocks = (n + kFirst - 1) / kFirst;
    Pyramid deg, any;
    deg.block = any.block = kFirst;
    deg.lo.assign(static_cast<std::size_t>(blocks) * kSlots, std::numeric_limits<float>::max());
    deg.hi.assign(static_cast<std::size_t>(blocks) * kSlots, std::numeric_limits<float>::lowest());
    any.lo = deg.lo;
    any.hi = deg.hi;
    constexpr double kBig = std::numeric_limits<double>::max();
    std::vector<double> lo(kSlots), hi(kSlots);
    for (int b = 0; b < blocks; ++b) {
        std::fill(lo.begin(), lo.end(), kBig);
        std::fill(hi.begin(), hi.end(), -kBig);
        const int f1 = std::min(n, (b + 1) * kFirst);
        for (int f = b * kFirst; f < f1; ++f) {
            const double* a = r.angles(f, 0);
            // Not measured (the arm of a frame without arm data): left out.
            const int s0 = !measured.empty() && !measured[static_cast<std::size_t>(f)] ? 9 : 0;
            for (int s = 0; s < 3; ++s) lo[s] = std::min(lo[s], a[s]), hi[s] = std::max(hi[s], a[s]);
            for (int s = s0 > 0 ? s0 : 3; s < kSlots; ++s) lo[s] = std::min(lo[s], a[s]), hi[s] = std::max(hi[s], a[s]);
        }
        for (int s = 0; s < kSlots; ++s) {
            if (lo[s] > hi[s]) continue;  // nothing measured in the block
            const std::size_t i = static_cast<std::size_t>(b) * kSlots + s;
            deg.lo[i] = static_cast<float>(lo[s]);
            deg.hi[i] = static_cast<float>(hi[s]);
            const CurveKey k{s / 3, s % 3};
            const double x = anybody_value(k, lo[s]), y = anybody_value(k, hi[s]);
            any.lo[i] = static_cast<float>(std::min(x, y));
            any.hi[i] = static_cast<float>(std::max(x, y));
        }
    }
    for (int which = 0; which < 2; ++which) {
        auto& levels = levels_out[which];
        levels.push_back(std::move(which == 0 ? deg : any));
        for (int block = kFirst * 16; block <= 65536 && block <= n; block *= 16) {
            const Pyramid& q = levels.back();
            Pyramid p;
            p.block = block;
            const int nb = (n + block - 1) / block;
            p.lo.assign(static_cast<std::size_t>(nb) * kSlots, std::numeric_limits<float>::max());
            p.hi.assign(static_cast<std::size_t>(nb) * kSlots, std::numeric_limits<float>::lowest());
            const int sub = static_cast<int>(q.lo.size() / kSlots);
            for (int b = 0; b < sub; ++b)
                for (int s = 0; s < kSlots; ++s) {
                    const std::size_t i = static_cast<std::size_t>(b / 16) * kSlots + s;
                    const std::size_t j = static_cast<std::size_t>(b) * kSlots + s;
                    p.lo[i] = std::min(p.lo[i], q.lo[j]);
                    p.hi[i] = std::max(p.hi[i], q.hi[j]);
                }
            levels.push_back(std::move(p));
        }
    }
}

void AngleModel::min_max(CurveKey k, int f0, int f1, double& lo, double& hi) const {
    lo = std::numeric_limits<double>::max();
    hi = std::numeric_limits<double>::lowest();
    const auto& levels = levels_[anybody_ ? 1 : 0];
    const int slot = k.node * 3 + k.axis;
    int f = std::max(0, f0);
    f1 = std::min(f1, frames());
    while (f < f1) {
        int L = static_cast<int>(levels.size()) - 1;
        while (L >= 0 && (f % levels[static_cast<std::size_t>(L)].block != 0 ||
                          f + levels[static_cast<std::size_t>(L)].block > f1))
            --L;
        if (L < 0) {
            const double v = value(f, k);
            if (!std::isnan(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
            ++f;
            continue;
        }
        const Pyramid& p = levels[static_cast<std::size_t>(L)];
        const std::size_t i = static_cast<std::size_t>(f / p.block) * kSlots + slot;
        lo = std::min(lo, static_cast<double>(p.lo[i]));
        hi = std::max(hi, static_cast<double>(p.hi[i]));
        f += p.block;
    }
}

std::vector<RomRow> AngleModel::rom(const std::vector<CurveKey>& keys) const {
    std::vector<RomRow> rows;
    if (!solved()) return rows;
    for (const CurveKey& k : keys) {
        RomRow r;
        r.key = k;
        // Exact (double) values, not the float pyramid.
        r.min = std::numeric_limits<double>::max();
        r.max = std::numeric_limits<double>::lowest();
        for (int f = 0; f < frames(); ++f) {
            const double v = value(f, k);
            if (std::isnan(v)) continue;  // not measured
            r.min = std::min(r.min, v);
            r.max = std::max(r.max, v);
        }
        if (r.min > r.max) r.min = r.max = std::numeric_limits<double>::quiet_NaN();
        rows.push_back(r);
    }
    return rows;
}

std::string AngleModel::rom_csv(const std::vector<CurveKey>& keys) const {
    std::string out =
        anybody_ ? "joint,axis,min,max,range (AnyBody values)\n" : "joint,axis,min_deg,max_deg,range_deg\n";
    char b[256];
    for (const RomRow& r : rom(keys)) {
        if (std::isnan(r.min))  // not measured in any frame: empty, as in the CLI's CSV
            std::snprintf(b, sizeof b, "%s,%s,,,\n", node_name(r.key.node).c_str(), axis_name(r.key.axis));
        else
            std::snprintf(b, sizeof b, "%s,%s,%.3f,%.3f,%.3f\n", node_name(r.key.node).c_str(), axis_name(r.key.axis),
                          r.min, r.max, r.range());
        out += b;
    }
    return out;
}

std::string AngleModel::node_name(int node) const {
    return hand_node_names(options_.hand)[static_cast<std::size_t>(node)];
}

}  // namespace rosemotion::editor
