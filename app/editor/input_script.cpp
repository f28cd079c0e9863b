#include "editor/input_script.hpp"

#include "util/error.hpp"
#include "util/io_util.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

namespace rosemotion::editor {

namespace {

std::string upper(std::string s) {
    for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

int button_code(const std::string& name) {
    std::string n = upper(name);
    if (n == "LEFT") return 0;
    if (n == "RIGHT") return 1;
    if (n == "MIDDLE") return 2;
    return -1;
}

// "ctrl+shift+z" -> key code and modifiers; false when the key is unknown.
bool parse_chord(const std::string& s, ScriptEvent& ev) {
    std::string rest = s;
    for (;;) {
        auto plus = rest.find('+');
        if (plus == std::string::npos || plus == 0 || plus + 1 == rest.size()) break;
        std::string mod = upper(rest.substr(0, plus));
        if (mod == "CTRL")
            ev.ctrl = true;
        else if (mod == "SHIFT")
            ev.shift = true;
        else if (mod == "ALT")
            ev.alt = true;
        else
            return false;
        rest = rest.substr(plus + 1);
    }
    ev.code = key_code(rest);
    // A modifier key held on its own is also a modifier state.
    if (ev.code == GLFW_KEY_LEFT_SHIFT) ev.shift = true;
    if (ev.code == GLFW_KEY_LEFT_CONTROL) ev.ctrl = true;
    if (ev.code == GLFW_KEY_LEFT_ALT) ev.alt = true;
    return ev.code >= 0;
}

}  // namespace

int key_code(const std::string& name) {
    std::string n = upper(name);
    if (n.size() == 1) {
        char c = n[0];
        if ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return c;  // GLFW uses ASCII for these
        switch (c) {
            case '-':
                return GLFW_KEY_MINUS;
            case '=':
                return GLFW_KEY_EQUAL;
            case '[':
                return GLFW_KEY_LEFT_BRACKET;
            case ']':
                return GLFW_KEY_RIGHT_BRACKET;
            case ';':
                return GLFW_KEY_SEMICOLON;
            case '\'':
                return GLFW_KEY_APOSTROPHE;
            case ',':
                return GLFW_KEY_COMMA;
            case '.':
                return GLFW_KEY_PERIOD;
            case '/':
                return GLFW_KEY_SLASH;
            case '\\':
                return GLFW_KEY_BACKSLASH;
            case '`':
                return GLFW_KEY_GRAVE_ACCENT;
            default:
                return -1;
        }
    }
    static const std::pair<const char*, int> named[] = {
        {"SPACE", GLFW_KEY_SPACE},         {"ENTER", GLFW_KEY_ENTER},        {"RETURN", GLFW_KEY_ENTER},
        {"ESCAPE", GLFW_KEY_ESCAPE},       {"ESC", GLFW_KEY_ESCAPE},         {"TAB", GLFW_KEY_TAB},
        {"BACKSPACE", GLFW_KEY_BACKSPACE}, {"DELETE", GLFW_KEY_DELETE},      {"INSERT", GLFW_KEY_INSERT},
        {"LEFT", GLFW_KEY_LEFT},           {"RIGHT", GLFW_KEY_RIGHT},        {"UP", GLFW_KEY_UP},
        {"DOWN", GLFW_KEY_DOWN},           {"HOME", GLFW_KEY_HOME},          {"END", GLFW_KEY_END},
        {"PAGEUP", GLFW_KEY_PAGE_UP},      {"PAGEDOWN", GLFW_KEY_PAGE_DOWN}, {"SHIFT", GLFW_KEY_LEFT_SHIFT},
        {"CTRL", GLFW_KEY_LEFT_CONTROL},   {"ALT", GLFW_KEY_LEFT_ALT},
    };
    for (auto& [k, v] : named)
        if (n == k) return v;
    if (n.size() >= 2 && n[0] == 'F') {
        int f = 0;
        for (std::size_t i = 1; i < n.size(); ++i) {
            if (!std::isdigit(static_cast<unsigned char>(n[i]))) return -1;
            f = f * 10 + (n[i] - '0');
        }
        if (f >= 1 && f <= 12) return GLFW_KEY_F1 + f - 1;
    }
    return -1;
}

namespace {

// Parses the lines of one script: the frame cursor, the events so far and
// where errors point (file:line).
class ScriptParser {
public:
    ScriptParser(const std::string& name, std::vector<ScriptEvent>& events) : name_(name), events_(events) {}
    int frame() const { return frame_; }

    void line(const std::string& raw, int line_no) {
        line_ = line_no;
        std::string text = raw;
        if (!text.empty() && text.back() == '\r') text.pop_back();
        std::istringstream ls(text.substr(0, text.find('#')));
        std::string cmd;
        if (ls >> cmd) command(cmd, ls);
    }

private:
    [[noreturn]] void fail(const std::string& msg) const { throw InputError(name_, msg, line_); }
    int read_int(std::istringstream& ls, const char* what) const {
        long v;
        if (!(ls >> v) || v < 0 || v > 100000000) fail(std::string("expected ") + what);
        return static_cast<int>(v);
    }
    double read_double(std::istringstream& ls, const char* what) const {
        double v;
        if (!(ls >> v) || !std::isfinite(v)) fail(std::string("expected ") + what);
        return v;
    }
    std::string rest_of_line(std::istringstream& ls, const char* what) const {
        std::string t;
        std::getline(ls >> std::ws, t);
        while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
        if (t.empty()) fail(std::string("expected ") + what);
        return t;
    }
    void push(ScriptEvent ev, int at_frame) {
        ev.frame = at_frame;
        ev.line = line_;
        events_.push_back(std::move(ev));
    }
    // A single-frame event must have nothing after its arguments.
    void push_checked(ScriptEvent ev, std::istringstream& ls, const std::string& cmd) {
        std::string extra;
        if (ls >> extra) fail("unexpected '" + extra + "' after '" + cmd + "'");
        push(std::move(ev), frame_);
    }
    void command(const std::string& cmd, std::istringstream& ls);

    const std::string& name_;
    std::vector<ScriptEvent>& events_;
    int frame_ = 0, line_ = 0;
};

void ScriptParser::command(const std::string& cmd, std::istringstream& ls) {
    using K = ScriptEvent::Kind;
    ScriptEvent ev{};
    std::string word;
    if (cmd == "frame") {
        const int f = read_int(ls, "a frame number >= 0 after 'frame'");
        if (f < frame_) fail("frame " + std::to_string(f) + " is before the current frame " + std::to_string(frame_));
        frame_ = f;
    } else if (cmd == "wait") {
        frame_ += read_int(ls, "a number of frames >= 0 after 'wait'");
    } else if (cmd == "mouse") {
        ev.kind = K::Mouse;
        ev.x = read_double(ls, "X Y after 'mouse'");
        ev.y = read_double(ls, "X Y after 'mouse'");
        push_checked(ev, ls, cmd);
    } else if (cmd == "down" || cmd == "up" || cmd == "click") {
        if (!(ls >> word) || (ev.code = button_code(word)) < 0)
            fail("expected left, right or middle after '" + cmd + "'");
        if (cmd != "click") {
            ev.kind = cmd == "down" ? K::Down : K::Up;
            push_checked(ev, ls, cmd);
            return;
        }
        double x, y;
        if (ls >> x) {  // click BUTTON X Y: move first
            if (!(ls >> y)) fail("expected X Y after 'click " + word + "'");
            ScriptEvent mv{};
            mv.kind = K::Mouse;
            mv.x = x;
            mv.y = y;
            push(mv, frame_);
        }
        ev.kind = K::Down;
        push(ev, frame_);
        ev.kind = K::Up;
        push(ev, frame_ + 1);
    } else if (cmd == "wheel") {
        ev.kind = K::Wheel;
        ev.x = read_double(ls, "a number of notches after 'wheel'");
        push_checked(ev, ls, cmd);
    } else if (cmd == "key" || cmd == "keydown" || cmd == "keyup") {
        if (!(ls >> word) || !parse_chord(word, ev))
            fail("unknown key '" + word + "' (expected e.g. SPACE, A, F1, LEFT, ctrl+z)");
        ev.kind = cmd == "keyup" ? K::KeyUp : K::KeyDown;
        if (cmd != "key") {
            push_checked(ev, ls, cmd);
            return;
        }
        push(ev, frame_);
        ev.kind = K::KeyUp;
        push(ev, frame_ + 1);
    } else if (cmd == "text") {
        ev.kind = K::Text;
        std::getline(ls >> std::ws, ev.text);
        if (ev.text.empty()) fail("expected the characters to type after 'text'");
        push(ev, frame_);
    } else if (cmd == "screenshot" || cmd == "drop") {
        ev.kind = cmd == "drop" ? K::Drop : K::Screenshot;
        ev.text = rest_of_line(ls, cmd == "drop" ? "a file after 'drop'" : "a PNG file name after 'screenshot'");
        push(ev, frame_);
    } else if (cmd == "quit") {
        ev.kind = K::Quit;
        push_checked(ev, ls, cmd);
    } else {
        fail("unknown command '" + cmd +
             "' (expected frame, wait, mouse, down, up, click, wheel, key, keydown, "
             "keyup, text, drop, screenshot or quit)");
    }
}

}  // namespace

// One command per line; see the header for the format. Events are kept in
// frame order (stable, so file order within a frame).
InputScript InputScript::parse(const std::string& text, const std::string& name) {
    InputScript s;
    ScriptParser parser(name, s.events_);
    std::istringstream in(text);
    std::string line;
    for (int line_no = 1; std::getline(in, line); ++line_no) parser.line(line, line_no);
    // A trailing `frame N` / `wait N` runs the script to that frame.
    s.last_frame_ = s.events_.empty() && parser.frame() == 0 ? -1 : parser.frame();
    for (const ScriptEvent& ev : s.events_) s.last_frame_ = std::max(s.last_frame_, ev.frame);
    std::stable_sort(s.events_.begin(), s.events_.end(),
                     [](const ScriptEvent& a, const ScriptEvent& b) { return a.frame < b.frame; });
    return s;
}

InputScript InputScript::load(const std::string& path) { return parse(read_file(path), path); }

void ScriptPlayer::apply(int frame, ImGuiIO& io) {
    screenshots_.clear();
    dropped_.clear();
    const auto& evs = script_.events();
    while (next_ < evs.size() && first_frame_ + evs[next_].frame <= frame) {
        const ScriptEvent& ev = evs[next_++];
        switch (ev.kind) {
            case ScriptEvent::Kind::Mouse:
                owns_mouse_ = true;
                mouse_x_ = ev.x;
                mouse_y_ = ev.y;
                break;
            case ScriptEvent::Kind::Down:
            case ScriptEvent::Kind::Up:
                owns_mouse_ = true;
                buttons_[ev.code] = ev.kind == ScriptEvent::Kind::Down;
                break;
            case ScriptEvent::Kind::Wheel:
                io.MouseWheel += static_cast<float>(ev.x);
                break;
            case ScriptEvent::Kind::KeyDown:
            case ScriptEvent::Kind::KeyUp: {
                bool down = ev.kind == ScriptEvent::Kind::KeyDown;
                io.KeysDown[ev.code] = down;
                if (ev.ctrl) ctrl_ = down;
                if (ev.shift) shift_ = down;
                if (ev.alt) alt_ = down;
                break;
            }
            case ScriptEvent::Kind::Text:
                io.AddInputCharactersUTF8(ev.text.c_str());
                break;
            case ScriptEvent::Kind::Screenshot:
                screenshots_.push_back(ev.text);
                break;
            case ScriptEvent::Kind::Drop:
                dropped_.push_back(ev.text);
                break;
            case ScriptEvent::Kind::Quit:
                quit_ = true;
                break;
        }
    }
    if (owns_mouse_) {
        io.MousePos = ImVec2(static_cast<float>(mouse_x_), static_cast<float>(mouse_y_));
        for (int b = 0; b < 3; ++b) io.MouseDown[b] = buttons_[b];
    }
    io.KeyCtrl = io.KeyCtrl || ctrl_;
    io.KeyShift = io.KeyShift || shift_;
    io.KeyAlt = io.KeyAlt || alt_;
}

}  // namespace rosemotion::editor
