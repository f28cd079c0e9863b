// The editor's 3D viewport: the renderer drawing the current frame into a
// texture-backed framebuffer the layout shows as an image, and the camera
// controls (orbit: left drag; pan: middle or shift+left drag; zoom: wheel;
// presets: keys 1-4; frame the hand: F). A click (no drag) picks the joint
// under the mouse. The scene of a frame comes from render/scene_builder.hpp
// (the same code as `rosemotion render`): figures, a ghost (the reference
// pose or a second file at the same time), a joint trail, labels.
#pragma once

#include "editor/damage.hpp"
#include "editor/motion_source.hpp"

#include "render/camera.hpp"
#include "render/gl_api.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/scene_builder.hpp"

#include <imgui.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace rosemotion::editor {

/// A framebuffer with an RGBA8 colour texture (what ImGui::Image shows) and
/// a 24-bit depth renderbuffer; resized on demand.
class TextureTarget {
public:
    explicit TextureTarget(const render::GlApi& gl) : gl_(gl) {}
    ~TextureTarget();
    TextureTarget(const TextureTarget&) = delete;
    TextureTarget& operator=(const TextureTarget&) = delete;
    /// (Re)allocates for width x height pixels when the size changed.
    /// Throws std::runtime_error when the framebuffer is incomplete.
    void resize(int width, int height);
    GLuint framebuffer() const { return fbo_; }
    GLuint texture() const { return color_; }
    /// Shows the picture at the cursor, width() x height() pixels, as an
    /// opaque FramebufferImage (editor/damage.hpp: copied into the window,
    /// not drawn as a textured quad), and advances the layout as ImGui::Image.
    void show();
    int width() const { return width_; }
    int height() const { return height_; }

private:
    void release();
    const render::GlApi& gl_;
    GLuint fbo_ = 0, color_ = 0, depth_ = 0;
    int width_ = 0, height_ = 0;
    FramebufferImage image_;  // what this frame's draw list points to
};

/// The translucent second pose: none, the reference pose of the angles, or
/// another file (set_ghost_file) at the same recording time.
enum class GhostMode { None, Reference, File };

/// What the viewport shows besides the figures.
struct ViewOptions {
    bool grid = true, axes = true, labels = false;
    GhostMode ghost = GhostMode::None;
    /// The reference of the Reference ghost (the curves' reference).
    ReferenceMode reference = ReferenceMode::FirstFrame;
    bool trail = false;
    std::string trail_joint;      ///< full joint name; empty: the index fingertip (hands) or the root
    double trail_window_s = 1.0;  ///< seconds of path before the frame
    bool operator==(const ViewOptions&) const = default;
};

/// A joint picked in the viewport: which figure of the frame and which
/// joint of it (for a hand figure the joint index is the hand node,
/// model/hand_skeleton.hpp), its name and where it was (scene units: mm for hands).
struct PickedJoint {
    int figure = -1, joint = -1;
    std::string name;
    Vec3 position;
    bool valid() const { return joint >= 0; }
};

class Viewport3D {
public:
    Viewport3D(render::Renderer& renderer, const MotionSource& source);

    /// Frames the camera on the whole take (sampled frames), keeping its angles.
    void frame_take();
    /// Frames the camera on one frame's figures (F: frame the hand), keeping its angles.
    void frame_figures(int frame);
    void apply_preset(render::ViewPreset preset);

    /// Draws the viewport as an ImGui image filling `size` (pixels) at the
    /// cursor, handles mouse input over it, and draws `frame` into the
    /// texture first (only when the frame, camera, options or size changed
    /// since the texture was drawn: a paused editor costs no 3D drawing).
    void draw(int frame, float width, float height);

    /// The viewport's picture of `frame` at width x height pixels (the
    /// current camera and options) in an offscreen target; the bound
    /// framebuffers are restored. The context must be current.
    render::Image snapshot(int frame, int width, int height);

    /// What the viewport draws: the clip's animation, the ghost file's and
    /// these options as the scene builder's (render/scene_builder.hpp).
    render::SceneInputs scene_inputs() const;
    render::ViewOptions scene_options() const;
    /// The scene of a frame (a clip position).
    render::Scene scene_of(int frame) const;
    double grid_spacing() const { return grid_spacing_; }

    /// Shows another file as the ghost (GhostMode::File): its figures at the
    /// same recording time. Throws InputError for a file that cannot be read.
    void set_ghost_file(const std::string& path);
    const std::string& ghost_file() const { return ghost_path_; }

    /// The joint nearest to window pixel (x, y) within `max_px` in `frame`
    /// (none: invalid). Uses the last drawn size and position.
    PickedJoint pick(int frame, float x, float y, float max_px = 14) const;
    /// The joint last picked by a click (invalid when none or cleared).
    const PickedJoint& picked() const { return picked_; }
    void clear_pick() { picked_ = {}; }
    /// Where a scene point lands in the window (pixels; false behind the eye).
    bool to_window(Vec3 p, double scene_radius, float& x, float& y) const;

    render::Camera& camera() { return camera_; }
    const render::Camera& camera() const { return camera_; }
    /// Times the texture was drawn (tests: a paused editor does not redraw).
    long draws() const { return draws_; }
    /// The texture the viewport's image shows (ImGui's id for it).
    ImTextureID texture_id() const {
        return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(target_.texture()));
    }
    /// The next draw() draws again.
    void invalidate() { drawn_.frame = -1; }
    /// The clip changed (an edit): the picture is drawn again unless it
    /// shows the same source frame with the same trail start. A ghost (the
    /// reference pose or a second file at the clip's time) may depend on the
    /// clip: then it is always drawn again.
    void edited() {
        if (options_.ghost != GhostMode::None) invalidate();
    }
    ViewOptions& options() { return options_; }
    /// The image's screen rectangle of the last draw (pixels, top-left origin).
    float x() const { return x_; }
    float y() const { return y_; }
    float width() const { return w_; }
    float height() const { return h_; }

private:
    void frame_on(const std::vector<Vec3>& points);
    void handle_mouse(int frame);

    render::Renderer& renderer_;
    const MotionSource& source_;
    TextureTarget target_;
    render::Camera camera_;
    ViewOptions options_;
    double grid_spacing_ = 20;
    std::unique_ptr<MotionSource> ghost_source_;
    std::string ghost_path_;
    PickedJoint picked_;
    // What the texture holds (to skip drawing the same picture again).
    // frame: the clip position; the picture shows the file's animation
    // frame `shown` (and a trail from animation frame `trail_first`).
    struct Drawn {
        int frame = -1, shown = -1, trail_first = -1, width = 0, height = 0;
        render::Camera camera;
        ViewOptions options;
        double grid_spacing = 0;
        std::string ghost_path, picked;
    } drawn_;
    float x_ = 0, y_ = 0, w_ = 0, h_ = 0;
    long draws_ = 0;
};

}  // namespace rosemotion::editor
