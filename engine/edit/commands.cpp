#include "edit/commands.hpp"

#include "util/json_number.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

namespace rosemotion {

using nlohmann::json;

std::size_t EditState::memory_bytes() const {
    std::size_t b = sizeof(EditState);
    for (const Clip& c : clips) b += c.memory_bytes();
    return b;
}

EditState initial_edit_state(int source_frame_count) {
    EditState s;
    s.clips.push_back(Clip::whole(source_frame_count, "Clip 1"));
    return s;
}

std::string format_clock(double seconds) {
    char buf[48];
    double t = seconds < 0 ? 0 : seconds;
    // Round to tenths first so 59.96 s prints as 1:00.0, not 0:60.0.
    long long tenths = std::llround(t * 10);
    long long h = tenths / 36000, m = tenths / 600 % 60, s = tenths / 10 % 60, d = tenths % 10;
    if (h > 0)
        std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld.%lld", h, m, s, d);
    else
        std::snprintf(buf, sizeof buf, "%lld:%02lld.%lld", m, s, d);
    return buf;
}

namespace {

Clip& clip_at(EditState& s, int clip) {
    if (clip < 0 || clip >= static_cast<int>(s.clips.size()))
        throw EditError("no clip " + std::to_string(clip) + " (the edit has " + std::to_string(s.clips.size()) + ")");
    return s.clips[static_cast<std::size_t>(clip)];
}

/// Source time (s from the take's first frame) at a clip position.
double time_at(const Clip& c, int position, const FrameTimeline& src) {
    return static_cast<double>(src.timestamp_us(c.source_frame(position)) - src.timestamp_us(0)) * 1e-6;
}

std::string span_text(const Clip& c, int first, int last, const FrameTimeline& src) {
    int n = last - first + 1;
    return format_clock(time_at(c, first, src)) + "-" + format_clock(time_at(c, last, src)) + " (" + std::to_string(n) +
           (n == 1 ? " frame)" : " frames)");
}

int get_int(const json& j, const char* key) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_number_integer())
        throw EditError(std::string("command needs an integer \"") + key + "\"");
    return it->get<int>();
}

std::string get_string(const json& j, const char* key) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_string()) throw EditError(std::string("command needs a string \"") + key + "\"");
    return it->get<std::string>();
}

// ---- cut, trim, split: snapshot of the clip before --------------------------------

class RangeCommand : public Command {
public:
    RangeCommand(bool keep, int clip, int first, int last) : keep_(keep), clip_(clip), first_(first), last_(last) {}
    void apply(EditState& s, const FrameTimeline& src) override {
        Clip& c = clip_at(s, clip_);
        Clip before = c;
        std::string span =
            (first_ >= 0 && last_ < c.frames() && first_ <= last_) ? span_text(c, first_, last_, src) : std::string();
        std::size_t markers_before = c.markers().size();
        if (keep_)
            c.keep_range(first_, last_);
        else
            c.remove_range(first_, last_);
        before_ = std::move(before);
        label_ = (keep_ ? "Trim to " : "Cut ") + span;
        std::size_t lost = markers_before - c.markers().size();
        if (lost) label_ += ", " + std::to_string(lost) + (lost == 1 ? " marker" : " markers") + " removed";
    }
    void revert(EditState& s) override { clip_at(s, clip_) = before_; }
    std::size_t memory_bytes() const override { return sizeof(*this) + before_.memory_bytes() + label_.capacity(); }
    json to_json() const override {
        return {{"op", keep_ ? "trim" : "cut"}, {"clip", clip_}, {"first", first_}, {"last", last_}};
    }

private:
    bool keep_;
    int clip_, first_, last_;
    Clip before_;
};

class SplitCommand : public Command {
public:
    SplitCommand(int clip, int position) : clip_(clip), position_(position) {}
    void apply(EditState& s, const FrameTimeline& src) override {
        Clip& c = clip_at(s, clip_);
        Clip before = c;
        std::string when = (position_ >= 0 && position_ < c.frames()) ? format_clock(time_at(c, position_, src)) : "";
        Clip tail = c.split_at(position_, "Clip " + std::to_string(s.clips.size() + 1));
        s.clips.insert(s.clips.begin() + clip_ + 1, std::move(tail));
        current_before_ = s.current;
        if (s.current > clip_) ++s.current;
        before_ = std::move(before);
        label_ = "Split " + before_.name() + " at " + when + " (frame " + std::to_string(position_ + 1) + ")";
    }
    void revert(EditState& s) override {
        s.clips.erase(s.clips.begin() + clip_ + 1);
        s.clips[static_cast<std::size_t>(clip_)] = before_;
        s.current = current_before_;
    }
    std::size_t memory_bytes() const override { return sizeof(*this) + before_.memory_bytes() + label_.capacity(); }
    json to_json() const override { return {{"op", "split"}, {"clip", clip_}, {"at", position_}}; }

private:
    int clip_, position_;
    int current_before_ = 0;
    Clip before_;
};

// ---- in/out ------------------------------------------------------------------------

class InOutCommand : public Command {
public:
    InOutCommand(int clip, int in, int out) : clip_(clip), in_(in), out_(out) {}
    void apply(EditState& s, const FrameTimeline& src) override {
        Clip& c = clip_at(s, clip_);
        int in0 = c.in(), out0 = c.out();
        c.set_in_out(in_, out_);
        in0_ = in0;
        out0_ = out0;
        label_ = "In/out " + span_text(c, in_, out_, src);
    }
    void revert(EditState& s) override { clip_at(s, clip_).set_in_out(in0_, out0_); }
    std::size_t memory_bytes() const override { return sizeof(*this) + label_.capacity(); }
    json to_json() const override { return {{"op", "in_out"}, {"clip", clip_}, {"in", in_}, {"out", out_}}; }
    std::string merge_key() const override { return "in_out:" + std::to_string(clip_); }
    void merge(const Command& next) override {
        const auto& n = dynamic_cast<const InOutCommand&>(next);
        in_ = n.in_;
        out_ = n.out_;
        label_ = n.label_;
    }

private:
    int clip_, in_, out_;
    int in0_ = 0, out0_ = 0;
};

// ---- markers -----------------------------------------------------------------------

class AddMarkerCommand : public Command {
public:
    AddMarkerCommand(int clip, int position, std::string label)
        : clip_(clip), position_(position), text_(std::move(label)) {}
    void apply(EditState& s, const FrameTimeline& src) override {
        Clip& c = clip_at(s, clip_);
        if (position_ < 0 || position_ >= c.frames())
            throw EditError("marker position " + std::to_string(position_) + " outside the clip");
        id_ = s.next_marker_id;
        c.add_marker(Marker{id_, c.source_frame(position_), text_});
        ++s.next_marker_id;
        label_ = "Add marker \"" + text_ + "\" at " + format_clock(time_at(c, position_, src));
    }
    void revert(EditState& s) override {
        clip_at(s, clip_).remove_marker(id_);
        s.next_marker_id = id_;
    }
    std::size_t memory_bytes() const override { return sizeof(*this) + text_.capacity() + label_.capacity(); }
    json to_json() const override {
        return {{"op", "marker_add"}, {"clip", clip_}, {"at", position_}, {"label", text_}};
    }

private:
    int clip_, position_;
    std::string text_;
    int id_ = 0;
};

class MoveMarkerCommand : public Command {
public:
    MoveMarkerCommand(int clip, int id, int position) : clip_(clip), id_(id), position_(position) {}
    void apply(EditState& s, const FrameTimeline& src) override {
        Clip& c = clip_at(s, clip_);
        const Marker* m = c.find_marker(id_);
        if (!m) throw EditError("no marker with id " + std::to_string(id_) + " in this clip");
        if (position_ < 0 || position_ >= c.frames())
            throw EditError("marker position " + std::to_string(position_) + " outside the clip");
        int from = m->source_frame;
        std::string name = m->label;
        c.move_marker(id_, c.source_frame(position_));
        from_ = from;
        label_ = "Move marker \"" + name + "\" to " + format_clock(time_at(c, position_, src));
    }
    void revert(EditState& s) override { clip_at(s, clip_).move_marker(id_, from_); }
    std::size_t memory_bytes() const override { return sizeof(*this) + label_.capacity(); }
    json to_json() const override { return {{"op", "marker_move"}, {"clip", clip_}, {"id", id_}, {"at", position_}}; }
    std::string merge_key() const override {
        return "marker_move:" + std::to_string(clip_) + ":" + std::to_string(id_);
    }
    void merge(const Command& next) override {
        const auto& n = dynamic_cast<const MoveMarkerCommand&>(next);
        position_ = n.position_;
        label_ = n.label_;
    }

private:
    int clip_, id_, position_;
    int from_ = 0;
};

class RenameMarkerCommand : public Command {
public:
    RenameMarkerCommand(int clip, int id, std::string text) : clip_(clip), id_(id), text_(std::move(text)) {}
    void apply(EditState& s, const FrameTimeline&) override {
        Clip& c = clip_at(s, clip_);
        const Marker* m = c.find_marker(id_);
        if (!m) throw EditError("no marker with id " + std::to_string(id_) + " in this clip");
        std::string old = m->label;
        c.rename_marker(id_, text_);
        label_ = "Rename marker \"" + old + "\" to \"" + text_ + "\"";
        old_ = std::move(old);
    }
    void revert(EditState& s) override { clip_at(s, clip_).rename_marker(id_, old_); }
    std::size_t memory_bytes() const override {
        return sizeof(*this) + text_.capacity() + old_.capacity() + label_.capacity();
    }
    json to_json() const override { return {{"op", "marker_rename"}, {"clip", clip_}, {"id", id_}, {"label", text_}}; }
    // Typing a name: consecutive renames of one marker are one step.
    std::string merge_key() const override {
        return "marker_rename:" + std::to_string(clip_) + ":" + std::to_string(id_);
    }
    void merge(const Command& next) override {
        const auto& n = dynamic_cast<const RenameMarkerCommand&>(next);
        text_ = n.text_;
        label_ = "Rename marker \"" + old_ + "\" to \"" + text_ + "\"";
    }

private:
    int clip_, id_;
    std::string text_, old_;
};

class DeleteMarkerCommand : public Command {
public:
    DeleteMarkerCommand(int clip, int id) : clip_(clip), id_(id) {}
    void apply(EditState& s, const FrameTimeline&) override {
        removed_ = clip_at(s, clip_).remove_marker(id_);
        label_ = "Delete marker \"" + removed_.label + "\"";
    }
    void revert(EditState& s) override { clip_at(s, clip_).add_marker(removed_); }
    std::size_t memory_bytes() const override { return sizeof(*this) + removed_.label.capacity() + label_.capacity(); }
    json to_json() const override { return {{"op", "marker_delete"}, {"clip", clip_}, {"id", id_}}; }

private:
    int clip_, id_;
    Marker removed_;
};

// ---- settings and selection ------------------------------------------------------------

class ReferenceCommand : public Command {
public:
    explicit ReferenceCommand(ReferenceMode m) : mode_(m) {}
    void apply(EditState& s, const FrameTimeline&) override {
        before_ = s.settings.reference;
        s.settings.reference = mode_;
        label_ = std::string("Reference: ") + to_string(mode_);
    }
    void revert(EditState& s) override { s.settings.reference = before_; }
    std::size_t memory_bytes() const override { return sizeof(*this) + label_.capacity(); }
    json to_json() const override { return {{"op", "reference"}, {"mode", to_string(mode_)}}; }

private:
    ReferenceMode mode_, before_ = ReferenceMode::FirstFrame;
};

const char* hand_name(HandType h) { return h == HandType::Left ? "left" : "right"; }

class HandCommand : public Command {
public:
    explicit HandCommand(HandType h) : hand_(h) {}
    void apply(EditState& s, const FrameTimeline&) override {
        before_ = s.settings.hand;
        s.settings.hand = hand_;
        label_ = std::string("Hand: ") + hand_name(hand_);
    }
    void revert(EditState& s) override { s.settings.hand = before_; }
    std::size_t memory_bytes() const override { return sizeof(*this) + label_.capacity(); }
    json to_json() const override { return {{"op", "hand"}, {"hand", hand_name(hand_)}}; }

private:
    HandType hand_, before_ = HandType::Right;
};

class SelectClipCommand : public Command {
public:
    explicit SelectClipCommand(int clip) : clip_(clip) {}
    void apply(EditState& s, const FrameTimeline&) override {
        const Clip& c = clip_at(s, clip_);
        before_ = s.current;
        s.current = clip_;
        label_ = "Select " + c.name();
    }
    void revert(EditState& s) override { s.current = before_; }
    std::size_t memory_bytes() const override { return sizeof(*this) + label_.capacity(); }
    json to_json() const override { return {{"op", "select"}, {"clip", clip_}}; }
    std::string merge_key() const override { return "select"; }
    void merge(const Command& next) override {
        clip_ = dynamic_cast<const SelectClipCommand&>(next).clip_;
        label_ = next.label();
    }

private:
    int clip_, before_ = 0;
};

}  // namespace

std::unique_ptr<Command> make_cut(int clip, int first, int last) {
    return std::make_unique<RangeCommand>(false, clip, first, last);
}
std::unique_ptr<Command> make_trim(int clip, int first, int last) {
    return std::make_unique<RangeCommand>(true, clip, first, last);
}
std::unique_ptr<Command> make_split(int clip, int position) { return std::make_unique<SplitCommand>(clip, position); }
std::unique_ptr<Command> make_set_in_out(int clip, int in, int out) {
    return std::make_unique<InOutCommand>(clip, in, out);
}
std::unique_ptr<Command> make_add_marker(int clip, int position, std::string label) {
    return std::make_unique<AddMarkerCommand>(clip, position, std::move(label));
}
std::unique_ptr<Command> make_move_marker(int clip, int marker_id, int position) {
    return std::make_unique<MoveMarkerCommand>(clip, marker_id, position);
}
std::unique_ptr<Command> make_rename_marker(int clip, int marker_id, std::string label) {
    return std::make_unique<RenameMarkerCommand>(clip, marker_id, std::move(label));
}
std::unique_ptr<Command> make_delete_marker(int clip, int marker_id) {
    return std::make_unique<DeleteMarkerCommand>(clip, marker_id);
}
std::unique_ptr<Command> make_set_reference(ReferenceMode mode) { return std::make_unique<ReferenceCommand>(mode); }
std::unique_ptr<Command> make_set_hand(HandType hand) { return std::make_unique<HandCommand>(hand); }
std::unique_ptr<Command> make_select_clip(int clip) { return std::make_unique<SelectClipCommand>(clip); }

std::unique_ptr<Command> command_from_json(const json& j) {
    if (!j.is_object()) throw EditError("a command is a JSON object");
    std::string op = get_string(j, "op");
    if (op == "cut") return make_cut(get_int(j, "clip"), get_int(j, "first"), get_int(j, "last"));
    if (op == "trim") return make_trim(get_int(j, "clip"), get_int(j, "first"), get_int(j, "last"));
    if (op == "split") return make_split(get_int(j, "clip"), get_int(j, "at"));
    if (op == "in_out") return make_set_in_out(get_int(j, "clip"), get_int(j, "in"), get_int(j, "out"));
    if (op == "marker_add") return make_add_marker(get_int(j, "clip"), get_int(j, "at"), get_string(j, "label"));
    if (op == "marker_move") return make_move_marker(get_int(j, "clip"), get_int(j, "id"), get_int(j, "at"));
    if (op == "marker_rename") return make_rename_marker(get_int(j, "clip"), get_int(j, "id"), get_string(j, "label"));
    if (op == "marker_delete") return make_delete_marker(get_int(j, "clip"), get_int(j, "id"));
    if (op == "reference") {
        auto m = parse_reference_mode(get_string(j, "mode"));
        if (!m) throw EditError("unknown reference mode \"" + get_string(j, "mode") + "\"");
        return make_set_reference(*m);
    }
    if (op == "hand") {
        std::string h = get_string(j, "hand");
        if (h != "left" && h != "right") throw EditError("hand is \"left\" or \"right\", not \"" + h + "\"");
        return make_set_hand(h == "left" ? HandType::Left : HandType::Right);
    }
    if (op == "select") return make_select_clip(get_int(j, "clip"));
    throw EditError("unknown command \"" + op + "\"");
}

// ---- state <-> JSON ----------------------------------------------------------------------

json state_to_json(const EditState& s) {
    json clips = json::array();
    for (const Clip& c : s.clips) {
        json segs = json::array();
        for (const Segment& g : c.segments()) segs.push_back({g.first, g.last});
        json markers = json::array();
        for (const Marker& m : c.markers())
            markers.push_back({{"id", m.id}, {"source_frame", m.source_frame}, {"label", m.label}});
        clips.push_back(
            {{"name", c.name()}, {"segments", segs}, {"in", c.in()}, {"out", c.out()}, {"markers", markers}});
    }
    return {{"clips", clips},
            {"current", s.current},
            {"reference", to_string(s.settings.reference)},
            {"hand", hand_name(s.settings.hand)},
            {"next_marker_id", s.next_marker_id}};
}

EditState state_from_json(const json& j, int source_frames) {
    if (!j.is_object() || !j.contains("clips") || !j["clips"].is_array() || j["clips"].empty())
        throw EditError("the state needs a non-empty \"clips\" array");
    EditState s;
    try {
        for (const json& jc : j["clips"]) {
            std::vector<Segment> segs;
            for (const json& g : jc.at("segments"))
                segs.push_back(
                    Segment{json_integer_at<int>(g.at(0), "segment"), json_integer_at<int>(g.at(1), "segment")});
            Clip c(std::move(segs), source_frames, jc.at("name").get<std::string>());
            c.set_in_out(json_integer_at<int>(jc.at("in"), "in"), json_integer_at<int>(jc.at("out"), "out"));
            for (const json& m : jc.at("markers"))
                c.add_marker(Marker{json_integer_at<int>(m.at("id"), "id"),
                                    json_integer_at<int>(m.at("source_frame"), "source_frame"),
                                    m.at("label").get<std::string>()});
            s.clips.push_back(std::move(c));
        }
        s.current = json_integer_at<int>(j.at("current"), "current");
        auto ref = parse_reference_mode(j.at("reference").get<std::string>());
        if (!ref) throw EditError("unknown reference mode \"" + j.at("reference").get<std::string>() + "\"");
        s.settings.reference = *ref;
        std::string hand = j.at("hand").get<std::string>();
        if (hand != "left" && hand != "right") throw EditError("hand is \"left\" or \"right\", not \"" + hand + "\"");
        s.settings.hand = hand == "left" ? HandType::Left : HandType::Right;
        s.next_marker_id = json_integer_at<int>(j.at("next_marker_id"), "next_marker_id");
    } catch (const json::exception& e) {
        throw EditError(std::string("malformed state: ") + e.what());
    }
    if (s.current < 0 || s.current >= static_cast<int>(s.clips.size()))
        throw EditError("current clip " + std::to_string(s.current) + " does not exist");
    return s;
}

}  // namespace rosemotion
