#include "formats/input.hpp"

#include "formats/leap/leap_recording.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <algorithm>
#include <cctype>

namespace rosemotion {

namespace {
std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}
bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

const char* to_string(InputKind kind) {
    switch (kind) {
        case InputKind::LeapRecording:
            return "Leap recording";
        case InputKind::Take:
            return "take";
        case InputKind::Bvh:
            return "BVH";
    }
    return "?";
}

const std::vector<std::string>& LoadedInput::notes() const {
    static const std::vector<std::string> none;
    if (bvh) return bvh->warnings;
    if (take) return take->info.warnings;
    return none;
}

InputKind sniff_input(std::string_view bytes, const std::string& name) {
    if (is_take_file(bytes)) return InputKind::Take;
    if (ends_with(lower(name), ".bvh")) return InputKind::Bvh;
    // Content sniff: a BVH starts with HIERARCHY (after a BOM/whitespace).
    std::size_t i = 0;
    if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xEF) i = 3;
    while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
    return lower(std::string(bytes.substr(i, 9))) == "hierarchy" ? InputKind::Bvh : InputKind::LeapRecording;
}

LoadedInput parse_input(std::string_view bytes, const std::string& name) {
    LoadedInput in;
    in.path = name;
    in.kind = sniff_input(bytes, name);
    switch (in.kind) {
        case InputKind::Take:
            in.take_file = parse_take_file(bytes, name);
            in.take = std::move(in.take_file->take);
            in.take_file->take = Take{};
            break;
        case InputKind::Bvh:
            in.bvh = parse_bvh(bytes, name);
            break;
        case InputKind::LeapRecording:
            in.take = parse_leap_recording(bytes, name);
            break;
    }
    return in;
}

LoadedInput load_input(const std::string& path) {
    // Size before sense: judge the first bytes before reading the file whole.
    std::int64_t size = 0;
    const std::string head = read_head(path, 4096, &size);
    const InputKind kind = sniff_input(head, path);
    if (kind == InputKind::Bvh) {
        check_bvh_head(head, size, path);
    } else if (kind == InputKind::LeapRecording) {
        if (const std::size_t nul = head.find('\0'); nul != std::string::npos)
            throw InputError(path, "not a text file: a NUL byte at byte " + std::to_string(nul) +
                                       " (a Leap recording, a take or a BVH file was expected; the file's " +
                                       std::to_string(size) + " bytes were not read)");
    }
    return parse_input(read_file(path), path);
}

// Declared in formats/take/take_file.hpp: the frames of a take or a Leap
// recording for the solver, the renderer and the editor, by the same rule.
std::shared_ptr<const FrameStore> read_frame_store(const std::string& path, TakeFileContents* contents, bool* is_take) {
    const bool take = sniff_input(read_head(path, 4096), path) == InputKind::Take;
    if (is_take) *is_take = take;
    if (take) return read_take_file_store(path, contents);
    LoadedInput in = load_input(path);
    if (!in.take) throw InputError(path, "is a BVH file; a Leap recording or a take is needed here");
    return FrameStore::from_take(std::move(*in.take), FrameStore::Precision::Double);
}

// Declared in formats/take/take_file.hpp: the replay source and the stand-in
// LeapC read frames through the same rule as every other reader.
Take read_take_or_recording(const std::string& path) {
    LoadedInput in = load_input(path);
    if (!in.take) throw InputError(path, "is a BVH file; a Leap recording or a take is needed here");
    return std::move(*in.take);
}

}  // namespace rosemotion
