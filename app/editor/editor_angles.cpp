// The editor's hooks for the joint angles: which source frames are solved
// and exported (the in/out range of the current clip), keeping the solve in
// step with the edit, and the curves area of the layout (curves_panel.hpp).
#include "editor/angle_model.hpp"
#include "editor/conditioned_angles.hpp"
#include "editor/curves_panel.hpp"
#include "editor/editor_app.hpp"
#include "editor/export_panel.hpp"

namespace rosemotion::editor {

void EditorApp::fill_export_clip(ExportRequest& q) const {
    if (!source_ || !angles_) return;
    const Clip& c = source_->clip();
    q.clip_frames = c.source_frames();
    q.options.list_in = c.in();
    q.options.list_out = c.out();
}

std::vector<int> EditorApp::range_frames() const {
    if (!angles_ || !angles_->available()) return {};
    return source_->clip().in_out_source_frames();
}

// Re-solves when the in/out range holds other source frames, re-times when
// only the clip around it changed (a cut before the in point moves the range
// on the timeline). Not during a drag of a handle: once, when it ends.
void EditorApp::sync_angles() {
    if (!angles_ || !angles_->available()) return;
    angles_->poll();  // a background solve that finished
    conditioned_->poll();
    if (gesture_) return;
    sync_conditioned();
    const Clip& c = source_->clip();
    AnglesKey key{c.segments(), c.in(), c.out(), session().current_clip()};
    if (key == angles_key_) return;
    const bool first = angles_key_.in < 0;
    angles_key_ = std::move(key);
    // The whole clip is solved and its in/out range kept (AngleModel::set_list_range).
    std::vector<int> frames = c.source_frames();
    const bool same_range = angles_->options().list_in == c.in() && angles_->options().list_out == c.out();
    if (!first && !angles_->solving() && same_range && frames == angles_->source_frames()) {
        angles_->retime(source_->source_time_fn());
    } else {
        angles_->set_list_range(c.in(), c.out());
        angles_->solve_in_background(std::move(frames), source_->source_time_fn());
    }
}

// The filtered curves follow the clip, the in/out range, the reference, the
// hand and the signal settings: a change starts a new conditioning on the
// worker (the previous curves stay until it is done). Off: forgotten.
void EditorApp::sync_conditioned() {
    if (!curves_->show_filtered) {
        if (condition_key_.store) conditioned_->clear(), condition_key_ = {};
        return;
    }
    const Clip& c = source_->clip();
    const SignalForm& f = *curves_->filter_form;
    ConditionKey key{{c.segments(), c.in(), c.out(), session().current_clip()},
                     angles_->store().get(),
                     static_cast<int>(angles_->options().reference),
                     static_cast<int>(angles_->options().hand),
                     f.filter,
                     f.order,
                     f.resample_hz,
                     f.cutoff_hz,
                     f.max_gap_ms};
    if (key == condition_key_) return;
    condition_key_ = std::move(key);
    ConditionRequest q;
    q.path = angles_->path();
    q.store = angles_->store();
    q.clip_frames = c.source_frames();
    q.in = c.in();
    q.out = c.out();
    q.reference = angles_->options().reference;
    q.hand = angles_->options().hand;
    q.slack_s = 0.5 * source_->file().mean_interval_s();
    const FrameStore& store = *q.store;
    for (int i = 0; i < static_cast<int>(c.segments().size()); ++i) {
        const Segment& s = c.segments()[static_cast<std::size_t>(i)];
        q.segments.push_back(
            {store.timestamp_us(s.first), store.timestamp_us(s.last), source_->time_s(c.segment_start(i))});
    }
    try {
        SignalForm on = f;
        on.on = true;
        q.signals = *on.options();
    } catch (const std::exception& e) {  // a bad value in the form: said in the toolbar
        conditioned_->fail(e.what());
        return;
    }
    conditioned_->request(std::move(q));
}

void EditorApp::draw_curves(const LayoutRects::Rect& r) {
    curves_rect_ = r;
    const Clip& c = source_->clip();
    // The cut points where the timeline draws them: between the last frame
    // of a segment and the first of the next.
    std::vector<double> cuts;
    for (int i = 1; i < static_cast<int>(c.segments().size()); ++i) {
        const int p = c.segment_start(i);
        cuts.push_back(0.5 * (source_->time_s(p - 1) + source_->time_s(p)));
    }
    if (angles_) {
        if (const auto& fm = conditioned_->model()) fm->set_anybody_values(angles_->anybody_values());
    }
    curves_->draw(r, angles_.get(), *source_, transport_, timeline_, source_->time_s(c.in()), source_->time_s(c.out()),
                  cuts, conditioned_.get());
}

}  // namespace rosemotion::editor
