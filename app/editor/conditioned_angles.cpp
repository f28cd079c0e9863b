#include "editor/conditioned_angles.hpp"

#include "util/error.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rosemotion::editor {

namespace {

// The segment holding source time `us` (within slack), or -1 (in a cut).
int segment_of(const std::vector<SegmentTime>& segs, std::int64_t us, double slack_s) {
    const auto slack = static_cast<std::int64_t>(std::llround(slack_s * 1e6));
    // First segment whose span ends at or after us - slack.
    auto it = std::lower_bound(segs.begin(), segs.end(), us - slack,
                               [](const SegmentTime& s, std::int64_t t) { return s.last_us < t; });
    if (it == segs.end() || us < it->first_us - slack) return -1;
    return static_cast<int>(it - segs.begin());
}

std::string summary_of(const SignalOptions& o, const SignalReport& r) {
    std::string s;
    char b[160];
    if (r.cutoff_hz > 0) {
        std::snprintf(b, sizeof b, "Butterworth %.3g Hz%s, order %d", r.cutoff_hz,
                      o.filter && o.filter->auto_cutoff ? " (Winter)" : "", r.order);
        s = b;
    }
    if (r.rate_hz > 0) {
        std::snprintf(b, sizeof b, "%s%.4g Hz", s.empty() ? "resampled at " : " \xC2\xB7 ", r.rate_hz);
        s += b;
    }
    const int filled = r.filled[0] + r.filled[1];
    if (filled > 0) {
        std::snprintf(b, sizeof b, "%s%d frame%s filled", s.empty() ? "" : " \xC2\xB7 ", filled,
                      filled == 1 ? "" : "s");
        s += b;
    }
    return s.empty() ? "as recorded" : s;
}

}  // namespace

ConditionedAngles::~ConditionedAngles() {
    if (job_) retired_.push_back(std::move(job_));
    reap(true);
}

void ConditionedAngles::reap(bool all) {
    for (auto it = retired_.begin(); it != retired_.end();) {
        if (all || (*it)->done) {
            (*it)->thread.join();
            it = retired_.erase(it);
        } else {
            ++it;
        }
    }
}

std::shared_ptr<AngleModel> ConditionedAngles::run(const ConditionRequest& q, std::string* summary) {
    SignalReport report;
    const ConditionedClip cc = condition_clip(q.store, q.clip_frames, q.in, q.out, q.signals, q.path, &report);
    auto model = std::make_shared<AngleModel>(q.path, cc.store);
    // The conditioned frames that lie in a clip segment, and the in/out
    // range among them (positions in that list).
    std::vector<int> frames;
    int list_in = -1, list_out = -1;
    const FrameStore& s = *cc.store;
    for (int k = 0; k < s.frames(); ++k) {
        if (segment_of(q.segments, s.timestamp_us(k), q.slack_s) < 0) continue;
        if (k >= cc.in && list_in < 0) list_in = static_cast<int>(frames.size());
        if (k <= cc.out) list_out = static_cast<int>(frames.size());
        frames.push_back(k);
    }
    if (list_in < 0 || list_out < list_in) throw InputError(q.path, "no conditioned frame in the in/out range");
    model->set_reference(q.reference);
    model->set_hand(q.hand);
    model->set_list_range(list_in, list_out);
    // Pure (copies and the immutable store): safe on this thread.
    auto time_of = [store = cc.store, segs = q.segments, slack = q.slack_s](int k) {
        const std::int64_t us = store->timestamp_us(k);
        const int i = std::max(0, segment_of(segs, us, slack));
        const SegmentTime& g = segs[static_cast<std::size_t>(i)];
        return g.clip_s + static_cast<double>(us - g.first_us) * 1e-6;
    };
    model->solve(std::move(frames), time_of);
    if (!model->error().empty()) throw InputError(q.path, model->error());
    if (summary) *summary = summary_of(q.signals, report);
    return model;
}

void ConditionedAngles::request(ConditionRequest q) {
    if (job_) retired_.push_back(std::move(job_));
    reap(false);
    auto job = std::make_unique<Job>();
    job->request = std::move(q);
    Job* j = job.get();
    j->thread = std::thread([j] {
        (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);
        try {
            j->model = run(j->request, &j->summary);
        } catch (const std::exception& e) {
            j->error = e.what();
        }
        j->done = true;
    });
    job_ = std::move(job);
}

bool ConditionedAngles::poll() {
    reap(false);
    if (!job_ || !job_->done) return false;
    take();
    return true;
}

void ConditionedAngles::wait() {
    if (job_) take();
}

// Joins the running job (done or not) and shows its result.
void ConditionedAngles::take() {
    job_->thread.join();
    model_ = std::move(job_->model);
    error_ = std::move(job_->error);
    summary_ = std::move(job_->summary);
    job_.reset();
}

void ConditionedAngles::clear() {
    if (job_) retired_.push_back(std::move(job_));
    reap(false);
    model_.reset();
    error_.clear();
    summary_.clear();
}

}  // namespace rosemotion::editor
