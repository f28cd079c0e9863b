// An edit file (.rmedit, docs/edit-format.md) as an input of the command
// line's convert, render and info: its source loaded once into a FrameStore
// (the same store the solver, renderer and exporters read), the journal
// replayed, and the current clip's in/out range as a list of source frames.
// Nothing is materialised: the exporters solve over that list
// (solve/solver.hpp solve(TrackCache, span<const int>, ...)).
#pragma once

#include "edit/edit_file.hpp"
#include "edit/frame_timeline.hpp"
#include "model/frame_store.hpp"

#include <memory>
#include <string>
#include <vector>

namespace rosemotion {

/// A FrameStore as an edit session's FrameTimeline (frame count and capture
/// times, microseconds on the take's clock). Holds the store alive.
class FrameStoreTimeline final : public FrameTimeline {
public:
    explicit FrameStoreTimeline(std::shared_ptr<const FrameStore> store) : store_(std::move(store)) {}
    int frame_count() const override { return store_->frames(); }
    std::int64_t timestamp_us(int source_frame) const override { return store_->timestamp_us(source_frame); }
    const std::shared_ptr<const FrameStore>& store() const { return store_; }

private:
    std::shared_ptr<const FrameStore> store_;
};

/// Does the file start with an edit header line ('{' then "format":
/// "rosemotion-edit" on the first line)? False when it cannot be read (the
/// ordinary reader then reports why). Reads at most the first 4 KiB.
bool file_is_edit(const std::string& path);

/// An opened edit, ready to export.
struct OpenedEdit {
    std::unique_ptr<EditFile> file;
    std::shared_ptr<const FrameStore> store;  ///< the source's frames
    std::vector<int> source_frames;           ///< the current clip's in/out range, clip order
    /// The whole current clip (clip order) and its in/out positions in it:
    /// what an export solves over (SolveOptions::list_in / list_out), so that
    /// the first accepted frame is the clip's, as for --range
    /// (docs/angles.md 5.3).
    std::vector<int> clip_frames;
    int in = 0, out = -1;
    const EditSession& session() const { return file->session(); }
    const Clip& clip() const { return file->session().clip(); }
};

/// Opens `path` with EditFile::open (source hash checked, journal replayed),
/// loading the source with read_frame_store (a take or a Leap recording).
/// Throws InputError naming the edit file and line: a missing source, a
/// changed source hash, a bad journal line, a source that is not a take or
/// a recording.
OpenedEdit open_edit_input(const std::string& path);

}  // namespace rosemotion
