// One function per parser that the fuzzers (tests/fuzz/fuzz_*.cpp, libFuzzer)
// and the normal suite's replay of tests/data/fuzz/ (tests/io_fuzz_replay.cpp)
// run an input through. A clean refusal is the parser's documented error
// (InputError; std::invalid_argument for lz-string); anything else escapes,
// and libFuzzer reports it (an uncaught exception aborts), as do crashes,
// sanitizer findings, time-outs and out-of-memory.
#pragma once

#include "anybody/anybody_results.hpp"
#include "edit/commands.hpp"
#include "edit/edit_file.hpp"
#include "edit/frame_timeline.hpp"
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/bvh/bvh_reader.hpp"
#include "formats/leap/leap_recording.hpp"
#include "formats/leap/lzstring.hpp"
#include "formats/take/take_file.hpp"
#include "util/error.hpp"

#include <zlib.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rosemotion::fuzz {

/// Outcome of one input: parsed, or refused with the documented error.
enum class Outcome { Parsed, Refused };

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

inline Outcome bvh(const std::uint8_t* data, std::size_t size) {
    try {
        BvhReadResult r = parse_bvh(text(data, size), "fuzz.bvh");
        (void)r;
        return Outcome::Parsed;
    } catch (const InputError&) {
        return Outcome::Refused;
    }
}

inline Outcome leap_json(const std::uint8_t* data, std::size_t size) {
    try {
        Take t = parse_leap_recording(text(data, size), "fuzz.json");
        (void)t;
        return Outcome::Parsed;
    } catch (const InputError&) {
        return Outcome::Refused;
    }
}

inline Outcome lzstring(const std::uint8_t* data, std::size_t size) {
    try {
        std::string s = lz_decompress_base64(text(data, size));
        // What decompresses also compresses and comes back the same.
        if (lz_decompress_base64(lz_compress_base64(s)) != s) throw std::logic_error("lz-string round trip differs");
        return Outcome::Parsed;
    } catch (const std::invalid_argument&) {
        return Outcome::Refused;
    }
}

inline Outcome take(const std::uint8_t* data, std::size_t size) {
    try {
        TakeFileContents c = parse_take_file(text(data, size), "fuzz.take");
        (void)c;
        return Outcome::Parsed;
    } catch (const InputError&) {
        return Outcome::Refused;
    }
}

/// The take harness with every checksum repaired first (docs/take-format.md:
/// header CRC32 at byte 60 over bytes 0-59 and the metadata; per chunk a
/// payload CRC32 at +16 and a header CRC32 at +20 over its first 20 bytes),
/// so the fuzzer reaches the chunk decoding instead of the checksum checks.
inline std::string repair_take_checksums(std::string b) {
    auto load32 = [&](std::size_t at) {
        std::uint32_t v;
        std::memcpy(&v, b.data() + at, 4);
        return v;
    };
    auto store32 = [&](std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); };
    auto crc = [&](std::size_t at, std::size_t n, uLong init = 0) {
        return static_cast<std::uint32_t>(
            crc32(init, reinterpret_cast<const Bytef*>(b.data() + at), static_cast<uInt>(n)));
    };
    if (b.size() < 64) return b;
    const std::uint32_t meta = load32(20);
    if (meta > b.size() - 64) return b;
    store32(60, static_cast<std::uint32_t>(crc32(crc(0, 60), reinterpret_cast<const Bytef*>(b.data() + 64), meta)));
    std::size_t pos = 64 + meta;
    while (pos + 24 <= b.size()) {
        if (std::memcmp(b.data() + pos, "RMCK", 4) != 0) {
            ++pos;
            continue;
        }
        const std::uint32_t n = load32(pos + 8);
        if (n > b.size() - pos - 24) break;
        store32(pos + 16, crc(pos + 24, n));
        store32(pos + 20, crc(pos, 20));
        pos += 24 + n;
    }
    return b;
}

inline Outcome take_repaired(const std::uint8_t* data, std::size_t size) {
    const std::string b = repair_take_checksums(std::string(text(data, size)));
    return take(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
}

inline Outcome anyscript(const std::uint8_t* data, std::size_t size) {
    try {
        AnyScriptModel m = parse_anyscript(text(data, size), "fuzz.any");
        // Written back unchanged, a file is byte for byte what was read.
        if (format_anyscript(m) != text(data, size)) throw std::logic_error("AnyScript round trip differs");
        return Outcome::Parsed;
    } catch (const InputError&) {
        return Outcome::Refused;
    }
}

inline Outcome anybody_log(const std::uint8_t* data, std::size_t size) {
    try {
        ConsoleLog l = parse_anybodycon_log(text(data, size), "fuzz.log");
        (void)l;
        return Outcome::Parsed;
    } catch (const InputError&) {
        return Outcome::Refused;
    }
}

inline Outcome anybody_output(const std::uint8_t* data, std::size_t size) {
    try {
        OutputFile f = parse_any_output_file(text(data, size), "fuzz.txt");
        if (f.data.size() != f.rows * f.columns.size()) throw std::logic_error("output file: rows x columns != values");
        return Outcome::Parsed;
    } catch (const InputError&) {
        return Outcome::Refused;
    }
}

/// The edit file (.rmedit): header and journal replayed over a source with
/// the frame count the header names (a stand-in timeline at 100 Hz, at most
/// 100,000 frames; other counts get 374 and are refused as a mismatch).
inline Outcome edit_file(const std::uint8_t* data, std::size_t size) {
    const std::string t(text(data, size));
    try {
        const EditHeader h = parse_edit_header("fuzz.rmedit", t);
        const int frames = h.source.frames >= 1 && h.source.frames <= 100000 ? h.source.frames : 374;
        EditReplay r = replay_edit_text("fuzz.rmedit", t, TimestampTimeline::uniform(frames, 100.0));
        // The state the journal leads to is one the format can hold: written
        // and read back, it is the same.
        const EditState s = r.session->state();
        if (state_from_json(state_to_json(s), frames) != s) throw std::logic_error("edit state round trip differs");
        return Outcome::Parsed;
    } catch (const InputError&) {
        return Outcome::Refused;
    }
}

/// The harnesses by name (tests/fuzz/fuzz_NAME.cpp, tests/data/fuzz/NAME/).
struct Harness {
    const char* name;
    Outcome (*run)(const std::uint8_t*, std::size_t);
};
inline constexpr Harness kHarnesses[] = {
    {"bvh", bvh},
    {"leap_json", leap_json},
    {"lzstring", lzstring},
    {"take", take},
    {"take_repaired", take_repaired},
    {"anyscript", anyscript},
    {"anybody_log", anybody_log},
    {"anybody_output", anybody_output},
    {"edit_file", edit_file},
};

}  // namespace rosemotion::fuzz
