// A clip: an edit of one take as an ordered list of ranges of SOURCE frames
// (0-based indices into the take's immutable frame store), with in/out
// points and labelled markers (docs/edit-format.md 2). A clip never holds
// frames, only segments, so copying one is cheap whatever the take's length
// (a 1-hour 120 Hz take of 432,000 frames is one 8-byte segment when whole).
//
// Words used throughout:
//   source frame  0-based index into the frame store (what segments hold);
//   position      0-based index of a frame in the clip's own order (what the
//                 timeline shows; position p plays source_frame(p)).
//
// Invariant: segments are non-empty and strictly increasing in source order,
// without overlap (commands only remove frames, they never reorder), so a
// source frame is in a clip at most once and both mappings are a binary
// search, O(log segments).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rosemotion {

/// An edit that cannot be applied (a range outside the clip, an unknown
/// marker, a cut that would leave nothing). The state is left unchanged.
class EditError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Inclusive range [first, last] of source frames.
struct Segment {
    int first = 0;
    int last = -1;
    int length() const { return last - first + 1; }
    bool operator==(const Segment&) const = default;
};

/// A labelled point of interest. Anchored to a SOURCE frame, so cutting
/// frames elsewhere never moves it in the recording; its clip position follows
/// (Clip::marker_position). A cut that removes its frame removes the marker
/// (the cut's undo brings it back). Ids are unique within an edit session.
struct Marker {
    int id = 0;
    int source_frame = 0;
    std::string label;
    bool operator==(const Marker&) const = default;
};

class Clip {
public:
    Clip() = default;
    /// A clip over the given segments (checked against the invariant above
    /// and against `source_frame_count`; throws EditError). In/out = whole clip.
    Clip(std::vector<Segment> segments, int source_frame_count, std::string name = {});
    /// Every frame of a take of `source_frame_count` (>= 1) frames.
    static Clip whole(int source_frame_count, std::string name = {});

    const std::string& name() const { return name_; }
    void set_name(std::string name) { name_ = std::move(name); }

    // ---- frames ---------------------------------------------------------
    const std::vector<Segment>& segments() const { return segments_; }
    /// Number of frames (positions) in the clip.
    int frames() const { return frames_; }
    bool empty() const { return frames_ == 0; }
    /// Source frame played at `position` (0 <= position < frames(), else
    /// std::out_of_range). O(log segments).
    int source_frame(int position) const;
    /// Position of a source frame, or -1 if it is not in the clip. O(log segments).
    int position_of(int source_frame) const;
    /// Index of the segment holding `position`.
    int segment_of(int position) const;
    /// Clip position of the first frame of segment `i`.
    int segment_start(int i) const { return starts_[static_cast<std::size_t>(i)]; }
    /// Source frames of positions [first, last] in clip order (the list the
    /// solver and the exporters take). Default: the whole clip.
    std::vector<int> source_frames() const;
    std::vector<int> source_frames(int first_position, int last_position) const;
    /// Source frames of the in/out range.
    std::vector<int> in_out_source_frames() const { return source_frames(in_, out_); }

    // ---- in/out (clip positions, inclusive; default the whole clip) -------
    int in() const { return in_; }
    int out() const { return out_; }
    /// True when in/out is narrower than the whole clip.
    bool has_in_out() const { return in_ != 0 || out_ != frames_ - 1; }
    /// Throws EditError unless 0 <= in <= out < frames().
    void set_in_out(int in, int out);

    // ---- markers (sorted by source frame, then id) --------------------------
    const std::vector<Marker>& markers() const { return markers_; }
    const Marker* find_marker(int id) const;
    /// Clip position of a marker (its source frame is in the clip by construction).
    int marker_position(const Marker& m) const { return position_of(m.source_frame); }
    /// Adds a marker at a source frame in the clip (throws EditError otherwise).
    void add_marker(Marker m);
    /// Removes and returns a marker (throws EditError for an unknown id).
    Marker remove_marker(int id);
    void move_marker(int id, int source_frame);
    void rename_marker(int id, std::string label);

    // ---- structural edits (the commands use these; each throws EditError and
    // leaves the clip unchanged when the range is invalid) -----------------
    /// Deletes positions [first, last]. Markers on removed frames go. In/out:
    /// points after the range shift left, points inside collapse onto the cut;
    /// an in/out lying wholly inside the cut becomes the whole clip. A cut of
    /// the whole clip is refused (a clip is never empty).
    void remove_range(int first, int last);
    /// Keeps only positions [first, last] (same rules for markers and in/out).
    void keep_range(int first, int last);
    /// Splits before `position` (1 <= position < frames()): this clip keeps
    /// [0, position-1], the returned clip holds the rest (named `tail_name`).
    /// Markers follow their frames; in/out is kept where it falls.
    Clip split_at(int position, std::string tail_name);

    /// Bytes this clip holds on the heap and inline (for the history budget).
    std::size_t memory_bytes() const;

    bool operator==(const Clip& o) const {
        return segments_ == o.segments_ && in_ == o.in_ && out_ == o.out_ && markers_ == o.markers_ && name_ == o.name_;
    }

private:
    void rebuild();  ///< starts_, frames_ from segments_
    void drop_markers_outside();
    void sort_markers();
    std::vector<Marker>::iterator marker_it(int id);

    std::vector<Segment> segments_;
    std::vector<int> starts_;  ///< clip position of each segment's first frame
    int frames_ = 0;
    int in_ = 0, out_ = -1;
    std::vector<Marker> markers_;
    std::string name_;
};

}  // namespace rosemotion
