// Scripted input for the editor: a small text format of timed input events,
// for the ui tests and for people making batch screenshots
// (`rosemotion edit --script FILE`). The same events drive the headless
// OSMesa host and the real GLFW window.
//
// One command per line; '#' starts a comment. Frames are UI frames counted
// from 0 (the first frame drawn); events are applied before their frame is
// built, in file order. Coordinates are pixels from the window's top-left.
//
//   frame N              following events happen at frame N (N >= the current one)
//   wait N               following events happen N frames later
//   mouse X Y            move the mouse
//   down BUTTON          press left, right or middle (held until `up`)
//   up BUTTON            release it
//   click BUTTON [X Y]   (move, then) press now and release on the next frame
//   wheel D              scroll D notches (positive: away from the user / up)
//   key NAME             press now, release on the next frame; NAME may carry
//                        modifiers: ctrl+z, ctrl+shift+z, shift+left
//   keydown NAME / keyup NAME
//   text STRING          type the rest of the line as characters
//   drop PATH            drop a file onto the window (the editor opens it)
//   screenshot FILE.png  write the window's picture after this frame is drawn
//   quit                 close the editor after this frame
//
// Key names: A-Z, 0-9, SPACE, ENTER, ESCAPE, TAB, BACKSPACE, DELETE, INSERT,
// LEFT, RIGHT, UP, DOWN, HOME, END, PAGEUP, PAGEDOWN, F1-F12, SHIFT, CTRL,
// ALT (held alone: `keydown SHIFT` ... `keyup SHIFT`) and the
// characters - = [ ] ; ' , . / \ ` (case-insensitive).
#pragma once

#include <string>
#include <vector>

struct ImGuiIO;

namespace rosemotion::editor {

/// Key codes are GLFW's (both hosts fill io.KeysDown[] with them).
int key_code(const std::string& name);  ///< -1 when unknown

struct ScriptEvent {
    enum class Kind { Mouse, Down, Up, Wheel, KeyDown, KeyUp, Text, Screenshot, Drop, Quit } kind;
    int frame = 0;
    int line = 0;                                   ///< line in the script file (messages)
    double x = 0, y = 0;                            ///< Mouse: position; Wheel: x = notches
    int code = 0;                                   ///< button (0 left, 1 right, 2 middle) or key code
    bool ctrl = false, shift = false, alt = false;  ///< KeyDown/KeyUp modifiers
    std::string text;                               ///< Text: UTF-8; Screenshot, Drop: path
};

class InputScript {
public:
    /// Parses script text; `name` names the source in errors. Throws
    /// InputError "name:line: ..." naming what was expected.
    static InputScript parse(const std::string& text, const std::string& name);
    static InputScript load(const std::string& path);

    const std::vector<ScriptEvent>& events() const { return events_; }
    /// The script's last frame: that of its last event or of a later
    /// trailing `frame`/`wait` line (-1 for an empty script).
    int last_frame() const { return last_frame_; }

private:
    std::vector<ScriptEvent> events_;  // by frame, then file order
    int last_frame_ = -1;
};

/// Plays a script into ImGui's (1.86) input state, frame by frame. Once the
/// script has moved the mouse it owns the mouse (position and buttons are
/// set every frame, over whatever the platform reported).
class ScriptPlayer {
public:
    /// The script's frame 0 is UI frame `first_frame`.
    explicit ScriptPlayer(InputScript script, int first_frame = 0)
        : script_(std::move(script)), first_frame_(first_frame) {}

    /// Applies the events of UI frame `frame` (and re-applies the held
    /// state) to io; call after the host filled io for this frame, before
    /// ImGui::NewFrame.
    void apply(int frame, ImGuiIO& io);
    /// Screenshots the events of the last applied frame asked for.
    const std::vector<std::string>& screenshots() const { return screenshots_; }
    /// Files the events of the last applied frame dropped onto the window.
    const std::vector<std::string>& dropped() const { return dropped_; }
    /// A `quit` was applied.
    bool quit() const { return quit_; }
    /// Every event has been applied by UI frame `frame`.
    bool finished(int frame) const { return next_ >= script_.events().size() && frame > last_frame(); }
    /// The UI frame of the last event (first_frame - 1 without events).
    int last_frame() const { return first_frame_ + script_.last_frame(); }

private:
    InputScript script_;
    int first_frame_ = 0;
    std::size_t next_ = 0;
    bool owns_mouse_ = false, quit_ = false;
    double mouse_x_ = 0, mouse_y_ = 0;
    bool buttons_[3] = {false, false, false};
    bool ctrl_ = false, shift_ = false, alt_ = false;
    std::vector<std::string> screenshots_, dropped_;
};

}  // namespace rosemotion::editor
