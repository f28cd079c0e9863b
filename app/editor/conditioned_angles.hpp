// The curves panel's second set of curves: the joint angles of the current
// clip after signal conditioning (resampling, gap filling, the zero-lag
// Butterworth filter: signal/conditioning.hpp), drawn over the raw ones.
// They are what the export panel and `rosemotion convert` of the edit with
// the same --resample / --filter / --max-gap write: the clip's frames
// become a take of their own (condition_clip), which is conditioned and
// solved over the whole clip with the clip's in/out range kept.
//
// Conditioning a long take, building its track cache and solving it take
// longer than a UI frame, so each request runs on a worker thread (nice
// 10, like AngleModel's background solve); a newer request supersedes one
// still running, and until poll() takes a result in the previous one stays
// shown.
//
// Time axis: conditioned frames carry the source's timestamps (or uniform
// ones between them when resampled). Each is placed on the clip's time axis
// through the clip segment whose source time span holds it; frames that
// fall inside a cut (resampling fills the stretch of time a cut left, or
// gap filling bridges it) belong to no segment and are not drawn.
#pragma once

#include "editor/angle_model.hpp"
#include "signal/conditioning.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace rosemotion::editor {

/// One clip segment on the time axes: its source timestamps and where its
/// first frame lies on the clip's time axis (ClipSource::time_s).
struct SegmentTime {
    std::int64_t first_us = 0, last_us = 0;
    double clip_s = 0;
};

struct ConditionRequest {
    std::string path;  ///< the opened file (messages)
    std::shared_ptr<const FrameStore> store;
    std::vector<int> clip_frames;  ///< the clip's source frames, clip order
    int in = 0, out = -1;          ///< clip positions of the in/out range
    SignalOptions signals;
    ReferenceMode reference = ReferenceMode::FirstFrame;
    HandType hand = HandType::Right;
    std::vector<SegmentTime> segments;
    /// Half the source's mean frame interval: how far outside a segment's
    /// span a conditioned frame may lie and still belong to it (s).
    double slack_s = 0;
};

class ConditionedAngles {
public:
    ConditionedAngles() = default;
    ~ConditionedAngles();
    ConditionedAngles(const ConditionedAngles&) = delete;
    ConditionedAngles& operator=(const ConditionedAngles&) = delete;

    /// Starts conditioning and solving `q` on a worker (supersedes a running one).
    void request(ConditionRequest q);
    /// Takes a finished request in (main thread, each UI frame); true when
    /// model() or error() changed.
    bool poll();
    /// Waits for the running request and takes it in (tests).
    void wait();
    /// Forgets the shown result (the curves are switched off).
    void clear();
    /// No curves, and why (a bad setting found before conditioning).
    void fail(std::string message) {
        clear();
        error_ = std::move(message);
    }
    bool running() const { return job_ != nullptr; }

    /// The conditioned clip's angles (null before the first result or after
    /// an error); its source frames are the conditioned take's frames.
    const std::shared_ptr<AngleModel>& model() const { return model_; }
    /// Why the last request gave no curves (the command line's message), or "".
    const std::string& error() const { return error_; }
    /// What the conditioning did, e.g. "Butterworth 6 Hz, order 4 · 57.6 Hz · 3 frames filled".
    const std::string& summary() const { return summary_; }

    /// The conditioned take and its solve for `q`, synchronously (the
    /// worker's body). Throws InputError as condition_clip does.
    static std::shared_ptr<AngleModel> run(const ConditionRequest& q, std::string* summary = nullptr);

private:
    struct Job {
        ConditionRequest request;
        std::shared_ptr<AngleModel> model;
        std::string error, summary;
        std::atomic<bool> done{false};
        std::thread thread;
    };
    std::unique_ptr<Job> job_;
    std::vector<std::unique_ptr<Job>> retired_;  // superseded, still running
    void reap(bool all);
    void take();

    std::shared_ptr<AngleModel> model_;
    std::string error_, summary_;
};

}  // namespace rosemotion::editor
