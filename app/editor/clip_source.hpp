// The editor's view of an edit: the opened file's frames (a MotionSource
// over SOURCE frames) seen through the current clip of an EditSession, as a
// MotionSource over CLIP POSITIONS (edit/clip.hpp). Transport, timeline,
// scrubbing and viewport all work on this one, so after a cut the removed
// range is gone from playback and the timeline.
//
// Clip time: within a segment, the recording's own timestamps (irregular
// Leap intervals kept); each following segment starts one mean frame
// interval after the previous one ends, so time is strictly increasing over
// a cut and the clip's duration is that of what it holds.
#pragma once

#include "editor/motion_source.hpp"

#include "edit/frame_timeline.hpp"
#include "edit/session.hpp"

#include <functional>
#include <memory>
#include <vector>

namespace rosemotion::editor {

/// The file's timestamps as the engine's FrameTimeline (microseconds).
class MotionSourceTimeline final : public FrameTimeline {
public:
    explicit MotionSourceTimeline(const MotionSource& s);
    int frame_count() const override { return static_cast<int>(ts_.size()); }
    std::int64_t timestamp_us(int f) const override { return ts_.at(static_cast<std::size_t>(f)); }

private:
    std::vector<std::int64_t> ts_;
};

class ClipSource final : public MotionSource {
public:
    /// `file` is the opened file; `session` must outlive this and be its edit.
    ClipSource(std::unique_ptr<MotionSource> file, const EditSession* session);

    /// Call after every change of the session's state (command, undo, redo).
    void refresh();
    void set_session(const EditSession* session) {
        session_ = session;
        refresh();
    }
    const MotionSource& file() const { return *file_; }
    const Clip& clip() const { return session_->clip(); }
    /// The source frame played at a clip position.
    int source_frame(int position) const { return clip().source_frame(position); }
    /// Clip time (s) of a source frame of the current clip, as a function
    /// holding a copy of the clip (it stays valid after later edits, not
    /// after the file is replaced). A frame outside the clip throws
    /// std::out_of_range. The curves' time axis (AngleModel::solve).
    std::function<double(int source_frame)> source_time_fn() const;

    const std::string& path() const override { return file_->path(); }
    std::string kind() const override { return file_->kind(); }
    int frames() const override { return clip().frames(); }
    double time_s(int position) const override;
    int hands_in_frame(int p) const override { return file_->hands_in_frame(source_frame(p)); }
    double confidence(int p) const override { return file_->confidence(source_frame(p)); }
    std::string hand_sides(int p) const override { return file_->hand_sides(source_frame(p)); }
    std::vector<render::Figure> figures(int p) const override;
    double floor_y() const override { return file_->floor_y(); }
    std::string unit() const override { return file_->unit(); }
    bool is_hand() const override { return file_->is_hand(); }
    const std::vector<std::string>& warnings() const override { return file_->warnings(); }
    const render::Animation& animation() const override { return file_->animation(); }
    int animation_frame(int p) const override { return file_->animation_frame(source_frame(p)); }
    int run_start(int p) const override;
    std::shared_ptr<const FrameStore> store() const override { return file_->store(); }

private:
    std::unique_ptr<MotionSource> file_;
    const EditSession* session_;
    std::vector<double> offset_s_;  ///< clip time of each segment's first frame
};

}  // namespace rosemotion::editor
