// The joint angles of the opened file for the curves panel and the export
// panel: the file's FrameStore (shared with playback, motion_source.hpp)
// and its TrackCache (built once when the file opens) and the solve over a list of source frames with the chosen
// reference and hand (re-run at once when either changes; a 10-minute
// 120 Hz take solves in tens of ms).
//
// Values are degrees (docs/angles.md 3: X, Y, Z rotation of each node
// relative to the reference pose). As in the command line's CSV and the
// exports (ArmEstimate::NotMeasured, docs/skeleton.md 6.1), the wrist (hand
// node) and elbow of frames without arm data are not measured: value() is
// NaN there and min_max() and rom() leave those frames out. With anybody_values() the values are
// those written into the AnyBody interpolation files (docs/anyscript.md:
// fingers and wrist negated, elbow pronation = 95 + Z; 2 decimals).
//
// Time: the timeline's axis. By default seconds from the file's first
// source frame; the editor passes a mapping to clip time (ClipSource), so
// after cuts the curves stay under the timeline's frames. Only Leap recordings and takes have angles here (a BVH: available() false).
#pragma once

#include "model/frame_store.hpp"
#include "solve/solver.hpp"
#include "solve/track_cache.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace rosemotion::editor {

/// One curve: a node (0..26, hand_node_names order) and an axis (0 X, 1 Y, 2 Z).
struct CurveKey {
    int node = 0, axis = 0;
    bool operator==(const CurveKey&) const = default;
};

/// Min / max of one curve over the solved frames.
struct RomRow {
    CurveKey key;
    double min = 0, max = 0;
    double range() const { return max - min; }
};

/// Seconds on the timeline's axis of a source frame (0-based).
using SourceTimeFn = std::function<double(int source_frame)>;

class AngleModel {
public:
    /// The angles of the opened file `path` over its FrameStore, the one
    /// playback draws (MotionSource::store(); not read again), with the
    /// TrackCache built here once. A null store (a BVH file) gives a model
    /// with available() false.
    AngleModel(std::string path, std::shared_ptr<const FrameStore> store);

    bool available() const { return cache_ != nullptr; }
    const std::string& path() const { return path_; }
    std::shared_ptr<const TrackCache> cache() const { return cache_; }
    std::shared_ptr<const FrameStore> store() const { return store_; }

    const SolveOptions& options() const { return options_; }
    /// Change the reference / hand and re-solve the current frame list.
    void set_reference(ReferenceMode mode);
    void set_hand(HandType hand);
    /// The hand of the first solve, before there is one (a new file): no
    /// solve is started.
    void preset_hand(HandType hand) { options_.hand = hand; }
    void preset_reference(ReferenceMode mode) { options_.reference = mode; }
    void set_anybody_values(bool on) { anybody_ = on; }
    /// The part of the solved list whose angles are kept (positions in the
    /// list, SolveOptions::list_in / list_out): the editor solves the whole
    /// clip and keeps its in/out range, so the first-frame reference is the
    /// clip's first accepted frame, as in `rosemotion convert` of the edit
    /// (docs/angles.md 5.3). Takes effect at the next solve.
    void set_list_range(int in, int out) {
        options_.list_in = in;
        options_.list_out = out;
    }
    bool anybody_values() const { return anybody_; }

    /// Solves over `source_frames` (0-based, in order). On InputError (no
    /// frame with the hand) the result is empty and error() says why.
    /// `time_of` places the accepted frames on the time axis (kept for
    /// later re-solves; empty: seconds from the file's first frame).
    void solve(std::vector<int> source_frames, SourceTimeFn time_of = {});
    /// Places the solved frames on a new time axis without solving again
    /// (the same frames after a cut elsewhere in the clip).
    void retime(SourceTimeFn time_of);
    /// As solve(), but a list of more than kBackgroundFrames frames is solved
    /// on a worker thread (the solve and its min/max pyramid; a 1-hour take
    /// takes longer than a UI frame): until poll() takes the result in, the
    /// previous solve stays shown and solving() is true. A newer request
    /// supersedes one still running.
    void solve_in_background(std::vector<int> source_frames, SourceTimeFn time_of);
    static constexpr std::size_t kBackgroundFrames = 50000;
    /// Takes a finished background solve in (main thread, each UI frame);
    /// true when the shown values changed.
    bool poll();
    bool solving() const { return job_ != nullptr; }
    /// Waits for a background solve and takes it in (tests, benchmarks).
    void wait();
    ~AngleModel();
    AngleModel(const AngleModel&) = delete;
    AngleModel& operator=(const AngleModel&) = delete;
    const std::vector<int>& source_frames() const { return frames_; }
    const std::string& error() const { return error_; }
    bool solved() const { return result_.frames() > 0; }
    const SolveResult& result() const { return result_; }

    /// The accepted frame of the solve that is source frame `source_frame`
    /// (-1 when it was not solved: outside in/out, or without the hand).
    int frame_of_source(int source_frame) const;
    /// Accepted frames of the solve, their time (s from the file's first frame).
    int frames() const { return result_.frames(); }
    double time_s(int f) const { return times_[static_cast<std::size_t>(f)]; }
    const std::vector<double>& times() const { return times_; }
    /// The value shown of a curve at accepted frame f (degrees; AnyBody
    /// transform applied when anybody_values()); NaN where not measured.
    double value(int f, CurveKey k) const;
    /// False for the wrist and elbow of a frame without arm data.
    bool measured(int f, CurveKey k) const {
        return (k.node != 1 && k.node != 2) || measured_.empty() || measured_[static_cast<std::size_t>(f)] != 0;
    }
    /// Accepted frames whose wrist and elbow are not measured.
    int unmeasured_frames() const { return unmeasured_; }
    /// Min and max of a curve over accepted frames [f0, f1) (f0 < f1), from
    /// a min/max pyramid: O(log n) per call whatever the span. Frames not
    /// measured are left out; none measured: lo > hi.
    void min_max(CurveKey k, int f0, int f1, double& lo, double& hi) const;
    /// Changes whenever the shown values change (a solve taken in, a new
    /// time axis, the AnyBody toggle): the curves keep their envelope until then.
    long generation() const { return generation_ * 2 + (anybody_ ? 1 : 0); }

    /// Range of motion of each curve over the whole solve.
    std::vector<RomRow> rom(const std::vector<CurveKey>& keys) const;
    /// "joint,axis,min_deg,max_deg,range_deg" then one line per row (classic
    /// locale, 3 decimals).
    std::string rom_csv(const std::vector<CurveKey>& keys) const;

    /// "RightHandIndex2" etc. for the solved hand.
    std::string node_name(int node) const;
    static const char* axis_name(int axis) { return axis == 0 ? "X" : axis == 1 ? "Y" : "Z"; }

private:
    struct Pyramid {
        int block = 1;
        std::vector<float> lo, hi;  // per block, per curve slot (frames/block x 81)
    };
    static double value_of(const SolveResult& r, const std::vector<std::uint8_t>& measured, int f, CurveKey k,
                           bool anybody);
    /// The AnyBody file's value of a degree value of curve k (monotonic in it).
    static double anybody_value(CurveKey k, double degrees);
    /// Per accepted frame: has arm data (empty: all have, or the frames
    /// without are the identity-arm estimate on purpose).
    static std::vector<std::uint8_t> measured_of(const SolveResult& r);
    static void build_levels(const SolveResult& r, const std::vector<std::uint8_t>& measured,
                             std::vector<Pyramid> (&levels)[2]);
    void rebuild();
    // A background solve: the thread fills it, poll() takes it in.
    struct Job {
        std::vector<int> frames;
        SourceTimeFn time_of;
        SolveResult result;
        std::vector<std::uint8_t> measured;
        std::vector<Pyramid> levels[2];
        std::string error;
        std::atomic<bool> done{false};
        std::atomic<bool> superseded{false};  // a newer request came: the rest of the work is skipped
        std::thread thread;
    };
    std::unique_ptr<Job> job_;
    std::vector<std::unique_ptr<Job>> retired_;  // superseded, still running: joined once done
    std::thread reaper_;                         // frees the solve poll() replaced
    void retire_job();

    std::string path_, error_;
    std::shared_ptr<const FrameStore> store_;
    std::shared_ptr<const TrackCache> cache_;
    SolveOptions options_;
    bool anybody_ = false;
    std::vector<int> frames_;
    SourceTimeFn time_of_;
    SolveResult result_;
    std::vector<std::uint8_t> measured_;
    int unmeasured_ = 0;
    long generation_ = 0;
    std::vector<double> times_;
    std::vector<Pyramid> levels_[2];  // [0] degrees, [1] AnyBody values
};

}  // namespace rosemotion::editor
