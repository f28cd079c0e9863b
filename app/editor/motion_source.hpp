// What the editor plays: the frames of one opened file, behind a small
// interface so the engine's editable take (issue 10: frame store, clip,
// track cache) can replace today's loader without touching the UI.
//
// A take or a Leap recording is read ONCE into a FrameStore
// (model/frame_store.hpp): a take straight from its records (Float), a
// recording through load_input (Double). That one store is shared, as
// store(), by playback (the renderer's Animation over it, as `rosemotion
// render` draws), the angles (AngleModel and its TrackCache) and the
// exports. A BVH file keeps its own path (its Motion; store() is null).
#pragma once

#include "model/frame_store.hpp"
#include "render/animation.hpp"
#include "render/scene.hpp"

#include <memory>
#include <string>
#include <vector>

namespace rosemotion::editor {

class MotionSource {
public:
    virtual ~MotionSource() = default;

    /// The file it was read from, as given.
    virtual const std::string& path() const = 0;
    /// "Leap recording", "take" or "BVH".
    virtual std::string kind() const = 0;
    /// Number of frames (>= 1; a file without frames does not open).
    virtual int frames() const = 0;
    /// Seconds from the first frame (non-decreasing with the frame index).
    virtual double time_s(int frame) const = 0;
    /// Hands tracked in a frame (0 while the sensor lost them); 1 for BVH.
    virtual int hands_in_frame(int frame) const = 0;
    /// The sensor's tracking confidence of a frame (0..1, the best of its
    /// hands; 0 without hands; 1 for BVH).
    virtual double confidence(int frame) const = 0;
    /// Which hands a frame has: "left", "right", "left + right", "" (none; BVH).
    virtual std::string hand_sides(int frame) const = 0;
    /// The figures to draw for a frame (0-based; out of range throws std::out_of_range).
    virtual std::vector<render::Figure> figures(int frame) const = 0;
    /// Floor height and length unit ("mm" for hands, "" when unknown), as render::Animation.
    virtual double floor_y() const = 0;
    virtual std::string unit() const = 0;
    virtual bool is_hand() const = 0;
    /// What the reader noticed (estimated arm, rebuilt bases, tolerated BVH quirks).
    virtual const std::vector<std::string>& warnings() const = 0;
    /// The renderer's animation behind the frames (for the scene building
    /// shared with `rosemotion render`, render/scene_builder.hpp) and its
    /// frame shown at `frame` (a clip maps its positions to source frames).
    virtual const render::Animation& animation() const = 0;
    virtual int animation_frame(int frame) const { return frame; }
    /// The first frame of the unbroken run that `frame` is in: the frames
    /// from it to `frame` follow each other in the file (a clip: the start
    /// of the segment, so a joint trail stops at a cut).
    virtual int run_start(int /*frame*/) const { return 0; }
    /// The file's frames, shared with the angles and the exports (Leap
    /// recordings and takes); nullptr for a BVH file.
    virtual std::shared_ptr<const FrameStore> store() const { return nullptr; }

    /// Duration from the first to the last frame, seconds.
    double duration_s() const { return time_s(frames() - 1); }
    /// The frame shown at playhead time t: the last frame whose time is <= t
    /// (frame 0 before the start, the last frame after the end).
    int frame_at(double t) const;
    /// The frame whose time is nearest to t (the earlier one on a tie).
    int nearest_frame(double t) const;
    /// Mean frame interval, seconds (1/60 for a single frame).
    double mean_interval_s() const { return frames() > 1 ? duration_s() / (frames() - 1) : 1.0 / 60; }
};

/// Opens a Leap recording (.json, .json.lz, JSON lines), take or BVH file.
/// Throws InputError (file and line/offset) for bad input or a file without frames.
std::unique_ptr<MotionSource> open_motion_source(const std::string& path);

}  // namespace rosemotion::editor
