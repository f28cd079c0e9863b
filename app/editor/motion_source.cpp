#include "editor/motion_source.hpp"

#include "formats/input.hpp"
#include "formats/take/take_file.hpp"
#include "render/animation.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

namespace rosemotion::editor {

int MotionSource::frame_at(double t) const {
    int lo = 0, hi = frames() - 1;
    if (t <= time_s(0)) return 0;
    while (lo < hi) {  // the last frame with time <= t
        int mid = lo + (hi - lo + 1) / 2;
        if (time_s(mid) <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

int MotionSource::nearest_frame(double t) const {
    int f = frame_at(t);
    if (f + 1 < frames() && time_s(f + 1) - t < t - time_s(f)) return f + 1;
    return f;
}

namespace {

// A BVH file: the renderer's Animation over its motion (one figure a frame).
class AnimationSource final : public MotionSource {
public:
    AnimationSource(std::string path, std::string kind, render::Animation anim, std::vector<std::string> warnings)
        : path_(std::move(path)), kind_(std::move(kind)), anim_(std::move(anim)), warnings_(std::move(warnings)) {}
    const std::string& path() const override { return path_; }
    std::string kind() const override { return kind_; }
    int frames() const override { return anim_.frames(); }
    double time_s(int frame) const override { return anim_.time_s(frame); }
    int hands_in_frame(int) const override { return 1; }
    double confidence(int) const override { return 1.0; }
    std::string hand_sides(int) const override { return ""; }
    std::vector<render::Figure> figures(int frame) const override { return anim_.figures(frame); }
    double floor_y() const override { return anim_.floor_y(); }
    std::string unit() const override { return anim_.unit(); }
    bool is_hand() const override { return anim_.is_hand(); }
    const std::vector<std::string>& warnings() const override { return warnings_; }
    const render::Animation& animation() const override { return anim_; }

private:
    std::string path_, kind_;
    render::Animation anim_;
    std::vector<std::string> warnings_;
};

// A take or a Leap recording: the one FrameStore of the opened file, drawn
// by the renderer's Animation over that same store (no copy of the frames),
// the per-frame queries answered from the store's hand flags.
class StoreSource final : public MotionSource {
public:
    StoreSource(std::string path, std::string kind, std::shared_ptr<const FrameStore> store)
        : path_(std::move(path)),
          kind_(std::move(kind)),
          store_(store),
          anim_(render::Animation::from_store(std::move(store))),
          warnings_(store_->info().warnings) {}
    const std::string& path() const override { return path_; }
    std::string kind() const override { return kind_; }
    int frames() const override { return anim_.frames(); }
    double time_s(int frame) const override { return anim_.time_s(frame); }
    int hands_in_frame(int frame) const override {
        check(frame);
        return store_->hand_count(frame);
    }
    double confidence(int frame) const override {
        check(frame);
        double c = 0;
        for (int h = 0; h < store_->hand_count(frame); ++h)  // float, as a take holds it
            c = std::max(c, static_cast<double>(static_cast<float>(store_->confidence(frame, h))));
        return c;
    }
    std::string hand_sides(int frame) const override {
        check(frame);
        bool left = false, right = false;
        for (int h = 0; h < store_->hand_count(frame); ++h)
            (store_->hand_type(frame, h) == HandType::Left ? left : right) = true;
        return left && right ? "left + right" : left ? "left" : right ? "right" : "";
    }
    std::vector<render::Figure> figures(int frame) const override { return anim_.figures(frame); }
    double floor_y() const override { return anim_.floor_y(); }
    std::string unit() const override { return anim_.unit(); }
    bool is_hand() const override { return anim_.is_hand(); }
    const std::vector<std::string>& warnings() const override { return warnings_; }
    const render::Animation& animation() const override { return anim_; }
    std::shared_ptr<const FrameStore> store() const override { return store_; }

private:
    void check(int frame) const {
        if (frame < 0 || frame >= store_->frames())
            throw std::out_of_range("frame " + std::to_string(frame) + " outside 0.." +
                                    std::to_string(store_->frames() - 1));
    }
    std::string path_, kind_;
    std::shared_ptr<const FrameStore> store_;
    render::Animation anim_;
    std::vector<std::string> warnings_;
};

}  // namespace

std::unique_ptr<MotionSource> open_motion_source(const std::string& path) {
    // A take is read straight into a Float store (no Take or Hand is built);
    // a Leap recording through load_input into a Double store; a BVH keeps
    // the motion (formats/input.hpp decides, as read_frame_store does).
    std::unique_ptr<MotionSource> src;
    if (sniff_input(read_head(path, 4096), path) == InputKind::Take) {
        src = std::make_unique<StoreSource>(path, to_string(InputKind::Take), read_take_file_store(path));
    } else {
        LoadedInput in = load_input(path);
        if (in.is_bvh()) {
            src = std::make_unique<AnimationSource>(
                path, "BVH", render::Animation::from_motion(std::move(in.bvh->motion)), in.notes());
        } else {
            src = std::make_unique<StoreSource>(
                path, to_string(in.kind), FrameStore::from_take(std::move(*in.take), FrameStore::Precision::Double));
        }
    }
    if (src->frames() == 0) throw InputError(path, "has no frames to show");
    return src;
}

}  // namespace rosemotion::editor
