// Leap recordings: leapjs-playback formatVersion 0.1 / 1 / 2 (.json, .json.lz),
// plain JSON arrays of v6 frames and JSON-lines streams (docs/recording.md 2-3).
#include "formats/leap/leap_recording.hpp"

#include "formats/leap/lzstring.hpp"
#include "solve/metacarpals.hpp"
#include "solve/reconstruct.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"
#include "util/json_number.hpp"
#include "util/text_limits.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rosemotion {

using json = nlohmann::json;

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Thrown inside frame conversion; the caller adds the file and frame number.
struct FrameError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const json* member(const json& obj, const char* key) {
    if (!obj.is_object()) return nullptr;
    auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) return nullptr;
    return &*it;
}

double num(const json& v, const char* what) {
    if (!v.is_number()) throw FrameError(std::string(what) + " is not a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) throw FrameError(std::string(what) + " is not finite");
    return d;
}

// An integer field: a finite number within int64 (truncated).
std::int64_t int_num(const json& v, const char* what) {
    const std::optional<std::int64_t> i = integer_of<std::int64_t>(num(v, what));
    if (!i) throw FrameError(std::string(what) + " is out of range");
    return *i;
}

std::int64_t opt_int(const json& obj, const char* key, std::int64_t fallback) {
    const json* v = member(obj, key);
    return v ? int_num(*v, key) : fallback;
}

Vec3 vec3(const json& v, const char* what) {
    if (!v.is_array() || v.size() != 3) throw FrameError(std::string(what) + " is not a 3-vector");
    return {num(v[0], what), num(v[1], what), num(v[2], what)};
}

Vec3 req_vec3(const json& obj, const char* key) {
    const json* v = member(obj, key);
    if (!v) throw FrameError(std::string("missing ") + key);
    return vec3(*v, key);
}

double opt_num(const json& obj, const char* key, double fallback) {
    const json* v = member(obj, key);
    return v ? num(*v, key) : fallback;
}

// [xBasis, yBasis, zBasis] rows -> basis with those vectors as columns.
Mat3 basis_from_rows(const json& v, const char* what) {
    if (!v.is_array() || v.size() != 3) throw FrameError(std::string(what) + " is not 3 basis vectors");
    return Mat3::from_columns(vec3(v[0], what), vec3(v[1], what), vec3(v[2], what));
}

// Legacy convention: left-hand bases are left-handed (x toward the pinky).
// Producers that wrote proper rotations for left hands (the Ultraleap bridge)
// get x negated; the hand type decides which convention is expected.
Mat3 to_legacy(Mat3 b, HandType type) {
    double det = determinant(b);
    bool want_negative = type == HandType::Left;
    if ((det < 0) != want_negative) {
        for (int r = 0; r < 3; ++r) b.m[r][0] = -b.m[r][0];
    }
    return b;
}

// leapjs-playback Recording.unPackFrameData: rebuild an object from a packed
// positional array and its key row.
json unpack(const json& keys, const json& values) {
    json out = json::object();
    if (!values.is_array()) return out;
    for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i) {
        const json& k = keys[i];
        const json& v = values[i];
        if (k.is_string()) {
            out[k.get<std::string>()] = v;
        } else if (k.is_object() && k.size() == 1) {
            const std::string name = k.begin().key();
            const json& spec = k.begin().value();
            if (v.is_null()) {
                out[name] = nullptr;
            } else if (spec.is_array() && !spec.empty() && spec[0].is_array()) {
                json arr = json::array();
                if (v.is_array())
                    for (const json& item : v) arr.push_back(unpack(spec[0], item));
                out[name] = std::move(arr);
            } else if (spec.is_array()) {
                out[name] = unpack(spec, v);
            }
        }
    }
    return out;
}

struct ConvertStats {
    bool any_bases_missing = false;
    bool any_arm_missing = false;
    bool any_carp_missing = false;
    bool any_carp_unestimated = false;   // a hand without palm direction or finger lengths
    ReconstructHistory own;              // continuity over a recording's frames
    ReconstructHistory* history = &own;  // or the caller's (a live stream)
};

Hand convert_hand(const json& h) {
    Hand hand;
    const json* type = member(h, "type");
    if (!type || !type->is_string()) throw FrameError("hand has no type");
    std::string t = type->get<std::string>();
    if (t == "left")
        hand.type = HandType::Left;
    else if (t == "right")
        hand.type = HandType::Right;
    else
        throw FrameError("hand type \"" + t + "\" is neither left nor right");
    hand.id = opt_int(h, "id", 0);
    hand.confidence = opt_num(h, "confidence", 1.0);
    hand.pinch_strength = opt_num(h, "pinchStrength", 0);
    hand.grab_strength = opt_num(h, "grabStrength", 0);
    hand.palm.position = req_vec3(h, "palmPosition");
    hand.palm.normal = req_vec3(h, "palmNormal");
    hand.palm.direction = req_vec3(h, "direction");
    hand.palm.stabilized_position =
        member(h, "stabilizedPalmPosition") ? req_vec3(h, "stabilizedPalmPosition") : hand.palm.position;
    hand.palm.velocity = member(h, "palmVelocity") ? req_vec3(h, "palmVelocity") : Vec3{};
    hand.palm.width_mm = opt_num(h, "palmWidth", 0);
    if (member(h, "elbow") && member(h, "wrist") && member(h, "armBasis")) {
        hand.has_arm = true;
        hand.arm.elbow = req_vec3(h, "elbow");
        hand.arm.wrist = req_vec3(h, "wrist");
        hand.arm.basis = to_legacy(basis_from_rows(*member(h, "armBasis"), "armBasis"), hand.type);
        hand.arm.width_mm = opt_num(h, "armWidth", 0);
    }
    return hand;
}

// Fills the digits of `hand` from its pointables. Returns whether every
// finger came with bases.
void convert_pointable(const json& p, Hand& hand, bool seen[5], bool& has_bases, bool& has_carp) {
    int type = -1;
    if (const json* t = member(p, "type"))  // beyond an int: reported as not a finger below
        type = static_cast<int>(std::clamp<std::int64_t>(int_num(*t, "pointable type"), -1, 1000));
    if (type < 0) {
        const json* id = member(p, "id");
        if (!id) throw FrameError("pointable has neither type nor id");
        type = static_cast<int>(int_num(*id, "pointable id") % 10);
    }
    if (type < 0 || type > 4) throw FrameError("pointable type " + std::to_string(type) + " is not a finger 0-4");
    if (seen[type]) throw FrameError("two pointables of finger type " + std::to_string(type) + " in one hand");
    seen[type] = true;
    Digit& d = hand.digits[type];
    if (const json* e = member(p, "extended")) d.extended = e->is_boolean() && e->get<bool>();
    Vec3 mcp = req_vec3(p, "mcpPosition");
    Vec3 pip = req_vec3(p, "pipPosition");
    Vec3 dip = req_vec3(p, "dipPosition");
    Vec3 tip = member(p, "btipPosition") ? req_vec3(p, "btipPosition") : req_vec3(p, "tipPosition");
    Vec3 carp = mcp;
    if (member(p, "carpPosition"))
        carp = req_vec3(p, "carpPosition");
    else
        has_carp = false;
    Vec3 joints[5] = {carp, mcp, pip, dip, tip};
    double width = opt_num(p, "width", 0);
    for (int b = 0; b < 4; ++b) {
        d.bones[b].prev_joint = joints[b];
        d.bones[b].next_joint = joints[b + 1];
        d.bones[b].width_mm = width;
    }
    const json* bases = member(p, "bases");
    if (bases) {
        if (!bases->is_array() || bases->size() != 4) throw FrameError("pointable bases is not 4 bones");
        for (int b = 0; b < 4; ++b) d.bones[b].basis = to_legacy(basis_from_rows((*bases)[b], "bases"), hand.type);
    } else {
        has_bases = false;
    }
}

// Converts one v6 frame object. Returns false for non-frame messages.
bool convert_frame(const json& f, Frame& out, ConvertStats& stats) {
    if (!f.is_object()) throw FrameError("frame is not a JSON object");
    const json* hands = member(f, "hands");
    const json* ts = member(f, "timestamp");
    if (!ts && !hands) return false;  // header {"version":6}, device events, ...
    if (!ts) throw FrameError("frame has no timestamp");
    Frame frame;
    frame.timestamp_us = int_num(*ts, "timestamp");
    frame.id = opt_int(f, "id", 0);
    frame.frame_rate = opt_num(f, "currentFrameRate", 0);
    if (hands && hands->is_array()) {
        for (const json& h : *hands) frame.hands.push_back(convert_hand(h));
    } else if (hands && !hands->is_array()) {
        throw FrameError("hands is not an array");  // e.g. the bridge's bare `undefined`
    }
    std::vector<std::array<bool, 5>> seen(frame.hands.size(), {false, false, false, false, false});
    std::vector<bool> bases_ok(frame.hands.size(), true), carp_ok(frame.hands.size(), true);
    if (const json* pts = member(f, "pointables"); pts && pts->is_array()) {
        for (const json& p : *pts) {
            if (const json* tool = member(p, "tool"); tool && tool->is_boolean() && tool->get<bool>()) continue;
            const json* hid = member(p, "handId");
            if (!hid) throw FrameError("pointable has no handId");
            auto id = int_num(*hid, "handId");
            std::size_t k = 0;
            while (k < frame.hands.size() && frame.hands[k].id != id) ++k;
            if (k == frame.hands.size()) continue;  // pointable of a hand not in the frame
            bool b = true, c = true;
            convert_pointable(p, frame.hands[k], seen[k].data(), b, c);
            if (!b) bases_ok[k] = false;
            if (!c) carp_ok[k] = false;
        }
    }
    std::vector<Hand> kept;
    for (std::size_t k = 0; k < frame.hands.size(); ++k) {
        Hand& h = frame.hands[k];
        int fingers = 0;
        for (bool s : seen[k]) fingers += s;
        if (fingers == 0) {
            h.has_fingers = false;  // "no fingers": keep the hand, the solver skips it
            kept.push_back(h);
            continue;
        }
        if (fingers != 5)
            throw FrameError("hand " + std::to_string(h.id) + " has " + std::to_string(fingers) +
                             " fingers, expected 5");
        if (!bases_ok[k]) {
            stats.any_bases_missing = true;
            reconstruct_bone_bases(h, stats.history);
        }
        if (!carp_ok[k]) {
            stats.any_carp_missing = true;
            // Without carpal positions the metacarpals take the palm's
            // orientation so MCP angles stay meaningful, and their bases are
            // estimated from the phalanges (docs/skeleton.md 6.2); the bone
            // bases above were rebuilt before, so they do not depend on it.
            Mat3 pb = palm_basis(h);
            for (int fi = 1; fi < 5; ++fi) h.digits[fi].bones[0].basis = pb;
            if (estimate_carpal_bases(h))
                h.carpals_estimated = true;  // kept per hand record in a take (recorder, replay)
            else
                stats.any_carp_unestimated = true;
        }
        if (!h.has_arm) stats.any_arm_missing = true;
        kept.push_back(h);
    }
    frame.hands = std::move(kept);
    out = std::move(frame);
    return true;
}

// `line_offset`: lines before `text` in the file (JSON-lines streams).
[[noreturn]] void throw_json_error(const json::parse_error& e, std::string_view text, const std::string& name,
                                   std::int64_t line_offset) {
    std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    TextLocation loc = locate(text.data(), text.data() + at);
    std::string what = e.what();
    auto pos = what.find("parse error");
    if (pos != std::string::npos) {
        auto colon = what.find(": ", pos);
        if (colon != std::string::npos) what = what.substr(colon + 2);
    }
    throw InputError(name, "invalid JSON: " + what, loc.line + line_offset, loc.column);
}

void finish_info(Take& take, const ConvertStats& stats) {
    if (stats.any_bases_missing) {
        take.info.bases_reconstructed = true;
        take.info.warnings.push_back(
            "no bone bases in the recording: reconstructed from joint positions by the hinge-axis method "
            "(roll about each bone axis is not observable)");
    }
    if (stats.any_carp_missing) {
        take.info.carpals_estimated = true;
        take.info.warnings.push_back(kCarpalsEstimatedNote);
        if (stats.any_carp_unestimated)
            take.info.warnings.push_back(
                "some hands have no usable palm direction or finger lengths: their metacarpals keep zero length");
    }
    if (stats.any_arm_missing) {
        take.info.arm_estimated = true;
        take.info.warnings.push_back(
            "no arm data: arm basis = identity, wrist = mean of the metacarpal bases, elbow = wrist - 250 mm along "
            "the first frame's hand direction (docs/skeleton.md 6.1)");
    }
}

void add_frames(Take& take, const json& frames, bool packed, const std::string& name, ConvertStats& stats) {
    const json* keys = nullptr;
    std::size_t start = 0;
    if (packed) {
        if (frames.empty() || !frames[0].is_array())
            throw InputError(name, "formatVersion 2 recording has no key row in frames[0]");
        keys = &frames[0];
        start = 1;
    }
    for (std::size_t i = start; i < frames.size(); ++i) {
        try {
            Frame fr;
            bool ok = packed ? convert_frame(unpack(*keys, frames[i]), fr, stats) : convert_frame(frames[i], fr, stats);
            if (ok) take.frames.push_back(std::move(fr));
        } catch (const FrameError& e) {
            throw InputError(name, "frame " + std::to_string(i - start + 1) + ": " + e.what());
        }
    }
}

}  // namespace

bool parse_v6_frame_json(std::string_view text, Frame& out, bool& had_bases, std::string* error,
                         ReconstructHistory* history) {
    ConvertStats stats;
    if (history) stats.history = history;
    try {
        if (json_nesting_beyond(text) != std::string_view::npos)
            throw std::runtime_error("JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        json j = json::parse(text);
        bool ok = convert_frame(j, out, stats);
        had_bases = !stats.any_bases_missing;
        return ok;
    } catch (const std::exception& e) {
        if (error) *error = e.what();
        return false;
    }
}

namespace {

// A JSON-lines stream: one v6 frame object per line (blank lines skipped);
// errors name the line.
void add_json_lines(Take& take, std::string_view text, const std::string& name, ConvertStats& stats) {
    take.info.format = "JSON lines of v6 frames";
    std::size_t pos = 0;
    std::int64_t line_no = 0;
    while (pos < text.size()) {
        std::size_t nl = text.find('\n', pos);
        if (nl == std::string_view::npos) nl = text.size();
        std::string_view line = text.substr(pos, nl - pos);
        ++line_no;
        bool blank =
            std::all_of(line.begin(), line.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
        if (!blank) {
            json j;
            try {
                j = json::parse(line);
            } catch (const json::parse_error& e) {
                throw_json_error(e, line, name, line_no - 1);
            } catch (const json::exception& e) {
                throw InputError(name, std::string("invalid JSON: ") + e.what(), line_no, 1);
            }
            try {
                Frame fr;
                if (convert_frame(j, fr, stats)) take.frames.push_back(std::move(fr));
            } catch (const FrameError& e) {
                throw InputError(name, e.what(), line_no, 1);
            }
        }
        pos = nl + 1;
    }
}

// A leapjs-playback recording {"metadata": ..., "frames": [...]}: format,
// device and declared rate and frame count from the metadata, then the frames.
void add_playback_recording(Take& take, const json& doc, bool lz, const std::string& name, ConvertStats& stats) {
    const json& meta = doc.contains("metadata") ? doc["metadata"] : json::object();
    std::string version = "?";
    if (const json* v = member(meta, "formatVersion")) version = v->is_string() ? v->get<std::string>() : v->dump();
    const json& frames = doc["frames"];
    if (!frames.is_array()) throw InputError(name, "\"frames\" is not an array");
    bool packed = !frames.empty() && frames[0].is_array() && !frames[0].empty() && frames[0][0].is_string();
    take.info.format = "leapjs-playback formatVersion " + version + (lz ? " (.json.lz)" : " (.json)");
    if (const json* g = member(meta, "generatedBy"); g && g->is_string())
        take.info.format += ", " + g->get<std::string>();
    if (const json* s = member(meta, "serviceVersion"); s && s->is_string())
        take.info.device = "Leap service " + s->get<std::string>();
    else if (const json* lv = member(meta, "leapVersion"); lv && lv->is_string())
        take.info.device = "Leap service " + lv->get<std::string>();
    if (const json* fr = member(meta, "frameRate")) {
        try {
            take.info.declared_frame_rate = fr->is_string() ? std::stod(fr->get<std::string>()) : fr->get<double>();
        } catch (...) {}
    }
    if (const json* n = member(meta, "frames"); n && n->is_number())
        take.info.declared_frames = json_integer<std::int64_t>(*n).value_or(0);
    add_frames(take, frames, packed, name, stats);
    if (take.info.declared_frames >= 0 && take.info.declared_frames != static_cast<std::int64_t>(take.frames.size()))
        take.info.warnings.push_back("metadata declares " + std::to_string(take.info.declared_frames) +
                                     " frames, the file holds " + std::to_string(take.frames.size()));
}

}  // namespace

Take parse_leap_recording(std::string_view bytes, const std::string& name) {
    Take take;
    take.info.source = name;
    std::string decoded;
    std::string_view text = bytes;
    bool lz = ends_with(name, ".lz");
    if (!lz) {
        // Sniff: lz-string base64 text never starts with '{' or '['.
        std::size_t i = 0;
        while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
        if (i < bytes.size() && bytes[i] != '{' && bytes[i] != '[' &&
            (std::isalnum(static_cast<unsigned char>(bytes[i])) || bytes[i] == '+' || bytes[i] == '/'))
            lz = true;
    }
    if (lz) {
        try {
            decoded = lz_decompress_base64(bytes);
        } catch (const std::exception& e) {
            throw InputError(name, std::string("not valid lz-string base64 data: ") + e.what());
        }
        text = decoded;
    }
    std::size_t first = 0;
    while (first < text.size() && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
    if (first == text.size()) throw InputError(name, "empty file: expected a Leap recording (JSON)");

    ConvertStats stats;
    json doc;
    bool json_lines = false;
    check_json_nesting(text, name);  // before the parser builds a tree of it
    try {
        doc = json::parse(text);
    } catch (const json::parse_error& e) {
        // A JSON-lines stream fails after its first value; try it line by line.
        if (text[first] == '{') {
            std::size_t nl = text.find('\n', first);
            if (nl != std::string_view::npos && e.byte > nl) json_lines = true;
        }
        if (!json_lines) throw_json_error(e, text, name, 0);
    } catch (const json::exception& e) {
        // Not a syntax error: a number out of range (1e400), found by the fuzzer.
        throw InputError(name, std::string("invalid JSON: ") + e.what());
    }
    if (json_lines) {
        add_json_lines(take, text, name, stats);
    } else if (doc.is_array()) {
        take.info.format = "JSON array of v6 frames";
        add_frames(take, doc, false, name, stats);
    } else if (doc.is_object() && doc.contains("frames")) {
        add_playback_recording(take, doc, lz, name, stats);
    } else if (doc.is_object()) {
        take.info.format = "single v6 frame";
        Frame fr;
        try {
            if (!convert_frame(doc, fr, stats))
                throw InputError(name, "JSON object is neither a recording nor a v6 frame");
        } catch (const FrameError& e) {
            throw InputError(name, e.what());
        }
        take.frames.push_back(std::move(fr));
    } else {
        throw InputError(name, "expected a JSON object or array, found " + std::string(doc.type_name()));
    }
    if (take.frames.empty()) throw InputError(name, "the recording holds no frames");
    for (std::size_t i = 1; i < take.frames.size(); ++i)
        if (take.frames[i].timestamp_us <= take.frames[i - 1].timestamp_us) {
            take.info.warnings.push_back("timestamps do not increase at frame " + std::to_string(i + 1) +
                                         " (a break in the stream)");
            break;
        }
    finish_info(take, stats);
    return take;
}

Take read_leap_recording(const std::string& path) { return parse_leap_recording(read_file(path), path); }

}  // namespace rosemotion
