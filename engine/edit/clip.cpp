#include "edit/clip.hpp"

#include <algorithm>
#include <string>

namespace rosemotion {

namespace {

std::string range_text(int first, int last) { return "[" + std::to_string(first) + ", " + std::to_string(last) + "]"; }

}  // namespace

Clip::Clip(std::vector<Segment> segments, int source_frame_count, std::string name)
    : segments_(std::move(segments)), name_(std::move(name)) {
    if (segments_.empty()) throw EditError("a clip needs at least one segment");
    int prev_last = -1;
    for (const Segment& s : segments_) {
        if (s.first < 0 || s.last < s.first || s.last >= source_frame_count || s.first <= prev_last)
            throw EditError("segment " + range_text(s.first, s.last) + " is empty, overlaps, is out of order or " +
                            "outside the source's " + std::to_string(source_frame_count) + " frames");
        prev_last = s.last;
    }
    rebuild();
    in_ = 0;
    out_ = frames_ - 1;
}

Clip Clip::whole(int source_frame_count, std::string name) {
    if (source_frame_count < 1) throw EditError("a clip needs a source with at least one frame");
    return Clip({Segment{0, source_frame_count - 1}}, source_frame_count, std::move(name));
}

void Clip::rebuild() {
    starts_.resize(segments_.size());
    int pos = 0;
    for (std::size_t i = 0; i < segments_.size(); ++i) {
        starts_[i] = pos;
        pos += segments_[i].length();
    }
    frames_ = pos;
}

int Clip::segment_of(int position) const {
    if (position < 0 || position >= frames_)
        throw std::out_of_range("clip position " + std::to_string(position) + " outside [0, " +
                                std::to_string(frames_ - 1) + "]");
    auto it = std::upper_bound(starts_.begin(), starts_.end(), position);
    return static_cast<int>(it - starts_.begin()) - 1;
}

int Clip::source_frame(int position) const {
    int i = segment_of(position);
    return segments_[static_cast<std::size_t>(i)].first + (position - starts_[static_cast<std::size_t>(i)]);
}

int Clip::position_of(int source_frame) const {
    auto it = std::upper_bound(segments_.begin(), segments_.end(), source_frame,
                               [](int f, const Segment& s) { return f < s.first; });
    if (it == segments_.begin()) return -1;
    --it;
    if (source_frame > it->last) return -1;
    return starts_[static_cast<std::size_t>(it - segments_.begin())] + (source_frame - it->first);
}

std::vector<int> Clip::source_frames() const { return frames_ ? source_frames(0, frames_ - 1) : std::vector<int>{}; }

std::vector<int> Clip::source_frames(int first_position, int last_position) const {
    if (first_position < 0 || last_position >= frames_ || last_position < first_position)
        throw std::out_of_range("clip positions " + range_text(first_position, last_position) + " outside [0, " +
                                std::to_string(frames_ - 1) + "]");
    std::vector<int> out;
    out.reserve(static_cast<std::size_t>(last_position - first_position + 1));
    int i = segment_of(first_position);
    int pos = first_position;
    while (pos <= last_position) {
        const Segment& s = segments_[static_cast<std::size_t>(i)];
        int start = starts_[static_cast<std::size_t>(i)];
        int from = s.first + (pos - start);
        int to = std::min(s.last, s.first + (last_position - start));
        for (int f = from; f <= to; ++f) out.push_back(f);
        pos += to - from + 1;
        ++i;
    }
    return out;
}

void Clip::set_in_out(int in, int out) {
    if (in < 0 || out < in || out >= frames_)
        throw EditError("in/out " + range_text(in, out) + " outside the clip's positions [0, " +
                        std::to_string(frames_ - 1) + "]");
    in_ = in;
    out_ = out;
}

// ---- markers ----------------------------------------------------------------

std::vector<Marker>::iterator Clip::marker_it(int id) {
    auto it = std::find_if(markers_.begin(), markers_.end(), [id](const Marker& m) { return m.id == id; });
    if (it == markers_.end()) throw EditError("no marker with id " + std::to_string(id) + " in this clip");
    return it;
}

const Marker* Clip::find_marker(int id) const {
    auto it = std::find_if(markers_.begin(), markers_.end(), [id](const Marker& m) { return m.id == id; });
    return it == markers_.end() ? nullptr : &*it;
}

void Clip::sort_markers() {
    std::stable_sort(markers_.begin(), markers_.end(), [](const Marker& a, const Marker& b) {
        return a.source_frame != b.source_frame ? a.source_frame < b.source_frame : a.id < b.id;
    });
}

void Clip::add_marker(Marker m) {
    if (position_of(m.source_frame) < 0)
        throw EditError("source frame " + std::to_string(m.source_frame) + " is not in the clip");
    if (find_marker(m.id)) throw EditError("marker id " + std::to_string(m.id) + " already used");
    markers_.push_back(std::move(m));
    sort_markers();
}

Marker Clip::remove_marker(int id) {
    auto it = marker_it(id);
    Marker m = std::move(*it);
    markers_.erase(it);
    return m;
}

void Clip::move_marker(int id, int source_frame) {
    auto it = marker_it(id);
    if (position_of(source_frame) < 0)
        throw EditError("source frame " + std::to_string(source_frame) + " is not in the clip");
    it->source_frame = source_frame;
    sort_markers();
}

void Clip::rename_marker(int id, std::string label) { marker_it(id)->label = std::move(label); }

void Clip::drop_markers_outside() {
    std::erase_if(markers_, [this](const Marker& m) { return position_of(m.source_frame) < 0; });
}

// ---- structural edits ---------------------------------------------------------

namespace {

/// Segments covering clip positions [a, b] of `c` (a <= b, both valid).
void append_slice(const Clip& c, int a, int b, std::vector<Segment>& out) {
    int i = c.segment_of(a);
    int pos = a;
    while (pos <= b) {
        const Segment& s = c.segments()[static_cast<std::size_t>(i)];
        int start = c.segment_start(i);
        Segment part{s.first + (pos - start), std::min(s.last, s.first + (b - start))};
        out.push_back(part);
        pos += part.length();
        ++i;
    }
}

}  // namespace

void Clip::remove_range(int first, int last) {
    if (first < 0 || last < first || last >= frames_)
        throw EditError("cut " + range_text(first, last) + " outside the clip's positions [0, " +
                        std::to_string(frames_ - 1) + "]");
    if (first == 0 && last == frames_ - 1) throw EditError("a cut of the whole clip would leave it empty");
    std::vector<Segment> kept;
    kept.reserve(segments_.size() + 1);
    if (first > 0) append_slice(*this, 0, first - 1, kept);
    if (last < frames_ - 1) append_slice(*this, last + 1, frames_ - 1, kept);
    const int n = last - first + 1;
    int in = in_, out = out_;
    segments_ = std::move(kept);
    rebuild();
    if (in >= first && out <= last) {
        in_ = 0;
        out_ = frames_ - 1;
    } else {
        in_ = in < first ? in : (in > last ? in - n : first);
        out_ = out < first ? out : (out > last ? out - n : first - 1);
    }
    drop_markers_outside();
}

void Clip::keep_range(int first, int last) {
    if (first < 0 || last < first || last >= frames_)
        throw EditError("trim " + range_text(first, last) + " outside the clip's positions [0, " +
                        std::to_string(frames_ - 1) + "]");
    std::vector<Segment> kept;
    append_slice(*this, first, last, kept);
    int in = in_, out = out_;
    segments_ = std::move(kept);
    rebuild();
    if (out < first || in > last) {
        in_ = 0;
        out_ = frames_ - 1;
    } else {
        in_ = std::max(in, first) - first;
        out_ = std::min(out, last) - first;
    }
    drop_markers_outside();
}

Clip Clip::split_at(int position, std::string tail_name) {
    if (position < 1 || position >= frames_)
        throw EditError("split at " + std::to_string(position) + " outside the clip's inner positions [1, " +
                        std::to_string(frames_ - 1) + "]");
    Clip tail = *this;
    tail.name_ = std::move(tail_name);
    tail.keep_range(position, frames_ - 1);
    keep_range(0, position - 1);
    return tail;
}

std::size_t Clip::memory_bytes() const {
    std::size_t b = sizeof(Clip) + segments_.capacity() * sizeof(Segment) + starts_.capacity() * sizeof(int) +
                    markers_.capacity() * sizeof(Marker) + name_.capacity();
    for (const Marker& m : markers_) b += m.label.capacity();
    return b;
}

}  // namespace rosemotion
