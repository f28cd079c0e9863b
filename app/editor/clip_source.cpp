#include "editor/clip_source.hpp"

#include <cmath>
#include <stdexcept>

namespace rosemotion::editor {

MotionSourceTimeline::MotionSourceTimeline(const MotionSource& s) {
    ts_.reserve(static_cast<std::size_t>(s.frames()));
    for (int f = 0; f < s.frames(); ++f) ts_.push_back(std::llround(s.time_s(f) * 1e6));
}

ClipSource::ClipSource(std::unique_ptr<MotionSource> file, const EditSession* session)
    : file_(std::move(file)), session_(session) {
    refresh();
}

void ClipSource::refresh() {
    const std::vector<Segment>& segs = clip().segments();
    offset_s_.assign(segs.size(), 0.0);
    const double gap = file_->mean_interval_s();
    for (std::size_t i = 1; i < segs.size(); ++i) {
        const Segment& prev = segs[i - 1];
        offset_s_[i] = offset_s_[i - 1] + (file_->time_s(prev.last) - file_->time_s(prev.first)) + gap;
    }
}

double ClipSource::time_s(int position) const {
    const Clip& c = clip();
    if (position < 0 || position >= c.frames()) throw std::out_of_range("clip position out of range");
    const int i = c.segment_of(position);
    const Segment& s = c.segments()[static_cast<std::size_t>(i)];
    const int src = s.first + (position - c.segment_start(i));
    return offset_s_[static_cast<std::size_t>(i)] + file_->time_s(src) - file_->time_s(s.first);
}

std::function<double(int)> ClipSource::source_time_fn() const {
    return [c = clip(), offsets = offset_s_, file = file_.get()](int sf) {
        const int p = c.position_of(sf);
        if (p < 0) throw std::out_of_range("source frame not in the clip");
        const int i = c.segment_of(p);
        const Segment& s = c.segments()[static_cast<std::size_t>(i)];
        return offsets[static_cast<std::size_t>(i)] + file->time_s(sf) - file->time_s(s.first);
    };
}

std::vector<render::Figure> ClipSource::figures(int p) const {
    if (p < 0 || p >= frames()) throw std::out_of_range("clip position out of range");
    return file_->figures(source_frame(p));
}

int ClipSource::run_start(int p) const {
    const Clip& c = clip();
    if (c.segments().empty()) return 0;
    return c.segment_start(c.segment_of(p));
}

}  // namespace rosemotion::editor
