// lz-string base64 (leapjs-playback .json.lz): corpus decoding, round trips,
// and corrupt input (docs/recording.md 2.3).
#include <doctest/doctest.h>

#include "formats/leap/lzstring.hpp"
#include "test_util.hpp"

#include <chrono>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using rosemotion::lz_compress_base64;
using rosemotion::lz_decompress_base64;

namespace {

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    REQUIRE_MESSAGE(f.good(), "cannot open ", path);
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::string base_name(const std::string& p) { return p.substr(p.find_last_of('/') + 1); }

// Cheap structural check of JSON text: starts with '{', ends with '}', and
// braces/brackets balance outside strings.
bool looks_like_json_object(const std::string& s) {
    if (s.empty() || s.front() != '{' || s.back() != '}') return false;
    long depth = 0;
    bool in_str = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
        char c = s[i];
        if (in_str) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                in_str = false;
            continue;
        }
        if (c == '"')
            in_str = true;
        else if (c == '{' || c == '[')
            ++depth;
        else if (c == '}' || c == ']') {
            if (--depth < 0) return false;
            if (depth == 0 && i + 1 != s.size()) return false;
        }
    }
    return depth == 0 && !in_str;
}

void append_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
        out.push_back(static_cast<char>(cp));
    } else if (cp < 0x800) {
        out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
        out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else if (cp < 0x10000) {
        out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
        out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
        out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else {
        out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
        out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
        out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
        out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
}

// Random UTF-8 text: mostly from a small alphabet (so the dictionary gets
// used), with Latin-1, BMP and astral code points mixed in.
std::string random_text(std::mt19937& rng, std::size_t n_code_points) {
    static const std::uint32_t pool[] = {'a',    'b',    'c',    ' ',     '{',     '"',      '0',    '1',  0xE9, 0xFC,
                                         0x20AC, 0x4E2D, 0x6587, 0x1F600, 0x1D11E, 0x10FFFF, 0xFFFD, 0x7F, 0};
    std::uniform_int_distribution<int> kind(0, 9);
    std::uniform_int_distribution<std::size_t> pick(0, std::size(pool) - 1);
    std::uniform_int_distribution<std::uint32_t> bmp(0x80, 0xD7FF), astral(0x10000, 0x10FFFF);
    std::string s;
    for (std::size_t i = 0; i < n_code_points; ++i) {
        int k = kind(rng);
        if (k < 7)
            append_utf8(s, pool[pick(rng)]);
        else if (k < 9)
            append_utf8(s, bmp(rng));
        else
            append_utf8(s, astral(rng));
    }
    return s;
}

// Decodes, accepting a result or std::invalid_argument; anything else fails.
enum class Outcome { Decoded, Rejected };
Outcome try_decode(const std::string& in, std::string* out = nullptr) {
    try {
        std::string r = lz_decompress_base64(in);
        if (out) *out = std::move(r);
        return Outcome::Decoded;
    } catch (const std::invalid_argument&) {
        return Outcome::Rejected;
    }
}

// Builds an lz-string stream by hand: values written LSB-first into an
// MSB-first bit stream, padded to 16-bit units, then base64.
class StreamBuilder {
public:
    StreamBuilder& put(std::uint32_t value, int nbits) {
        for (int i = 0; i < nbits; ++i, value >>= 1) bits_.push_back(value & 1);
        return *this;
    }
    std::string base64() const {
        std::vector<bool> b = bits_;
        while (b.size() % 16) b.push_back(false);
        std::string bytes;
        for (std::size_t i = 0; i < b.size(); i += 8) {
            int v = 0;
            for (int k = 0; k < 8; ++k) v = (v << 1) | (b[i + static_cast<std::size_t>(k)] ? 1 : 0);
            bytes.push_back(static_cast<char>(v));
        }
        static const char a[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        std::string out;
        for (std::size_t i = 0; i < bytes.size(); i += 3) {
            const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
            std::uint32_t v = 0;
            for (std::size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
            for (std::size_t k = 0; k < 4; ++k) out.push_back(k <= n ? a[(v >> (18 - 6 * k)) & 63] : '=');
        }
        return out;
    }

private:
    std::vector<bool> bits_;
};

}  // namespace

TEST_CASE("lzstring: hand-built streams") {
    // First code (2 bits) 1 = 16-bit literal; later codes are 3 bits wide.
    CHECK(lz_decompress_base64(StreamBuilder().put(2, 2).base64()) == "");
    CHECK(lz_decompress_base64(StreamBuilder().put(0, 2).put('A', 8).put(2, 3).base64()) == "A");
    // A lone surrogate becomes U+FFFD; a pair becomes one 4-byte code point.
    CHECK(lz_decompress_base64(StreamBuilder().put(1, 2).put(0xD800, 16).put(2, 3).base64()) == "\xEF\xBF\xBD");
    CHECK(
        lz_decompress_base64(StreamBuilder().put(1, 2).put(0xD83D, 16).put(1, 3).put(0xDE00, 16).put(2, 3).base64()) ==
        "\xF0\x9F\x98\x80");
    // "A", then code 4 (= the entry being defined, w + w[0] = "AA"), end.
    CHECK(lz_decompress_base64(StreamBuilder().put(0, 2).put('A', 8).put(4, 3).put(2, 3).base64()) == "AAA");
    // Code 5 is beyond the dictionary (size 4 after the first literal).
    try {
        (void)lz_decompress_base64(StreamBuilder().put(0, 2).put('A', 8).put(5, 3).put(2, 3).base64());
        FAIL("accepted a code beyond the dictionary");
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        CHECK(what.find("beyond dictionary") != std::string::npos);
        CHECK(what.find("offset 1") != std::string::npos);  // bit 10 is in the second character
    }
    CHECK_THROWS_AS(lz_decompress_base64(StreamBuilder().put(3, 2).base64()), std::invalid_argument);
    // No end marker: the stream runs out of bits.
    CHECK_THROWS_AS(lz_decompress_base64(StreamBuilder().put(0, 2).put('A', 8).put(3, 3).base64()),
                    std::invalid_argument);
}

TEST_CASE("lzstring: every corpus .json.lz decodes, pinch-57fps is byte-identical") {
    const auto files = testutil::list_dir(testutil::data("corpus/leap"), ".lz");
    REQUIRE(files.size() == 4);
    for (const auto& path : files) {
        CAPTURE(path);
        const std::string lz = slurp(path);
        const auto t0 = std::chrono::steady_clock::now();
        const std::string json = lz_decompress_base64(lz);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        MESSAGE(base_name(path), ": ", lz.size(), " B -> ", json.size(), " B in ", ms, " ms");
        CHECK(looks_like_json_object(json));
        if (base_name(path) == "pinch-57fps.json.lz") {
            const std::string expected = slurp(testutil::data("corpus/leap/pinch-57fps.json"));
            CHECK(json.size() == expected.size());
            CHECK(json == expected);
        }
        // The encoder reproduces the file exactly (it was written by lz-string 1.3.3).
        CHECK(lz_compress_base64(json) == lz);
    }
}

TEST_CASE("lzstring: whitespace in the base64 text is ignored") {
    const std::string lz = slurp(testutil::data("corpus/leap/pinch-57fps.json.lz"));
    std::string wrapped;
    for (std::size_t i = 0; i < lz.size(); i += 76) wrapped += lz.substr(i, 76) + (i % 3 ? "\r\n" : "\n \t");
    CHECK(lz_decompress_base64(wrapped) == lz_decompress_base64(lz));
    CHECK(lz_decompress_base64(" Q A\nA=\r\n") == "");
}

TEST_CASE("lzstring: round trips") {
    const std::vector<std::string> samples = {
        "",
        "a",
        "ab",
        "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa",
        "abababababababababababababababababab",
        "hello hello hello world",
        std::string("nul\0inside", 10),
        "{\"frames\":[[1,2,3],[1,2,3],[1,2,3]],\"metadata\":{\"formatVersion\":2}}",
        "h\xC3\xA9llo w\xC3\xB6rld \xE2\x82\xAC\xE2\x82\xAC",       // é ö €€
        "\xE4\xB8\xAD\xE6\x96\x87\xE4\xB8\xAD\xE6\x96\x87",         // 中文中文
        "\xF0\x9F\x98\x80\xF0\x9D\x84\x9E\xF0\x9F\x98\x80 astral",  // 😀𝄞😀
        "\xF4\x8F\xBF\xBF\xEF\xBF\xBF\xEF\xBF\xBD",                 // U+10FFFF U+FFFF U+FFFD
        "\xF0\x9F\x98\x80",                                         // a lone astral char
    };
    for (const auto& s : samples) {
        CAPTURE(s);
        const std::string b64 = lz_compress_base64(s);
        CHECK(b64.size() % 4 == 0);
        CHECK(lz_decompress_base64(b64) == s);
    }
    CHECK(lz_compress_base64("") == "QAA=");

    std::mt19937 rng(20240531);
    std::uniform_int_distribution<std::size_t> len(0, 3000);
    for (int i = 0; i < 300; ++i) {
        const std::string s = random_text(rng, len(rng));
        const std::string back = lz_decompress_base64(lz_compress_base64(s));
        REQUIRE_MESSAGE(back == s, "random round trip ", i, " (", s.size(), " bytes)");
    }
    // Long enough for the code width to pass 16 bits.
    const std::string big = random_text(rng, 200000);
    CHECK(lz_decompress_base64(lz_compress_base64(big)) == big);
}

TEST_CASE("lzstring: invalid UTF-8 given to the encoder is rejected") {
    CHECK_THROWS_AS(lz_compress_base64("ab\xFF"), std::invalid_argument);
    CHECK_THROWS_AS(lz_compress_base64("\xC3"), std::invalid_argument);
    CHECK_THROWS_AS(lz_compress_base64("\xED\xA0\x80"), std::invalid_argument);  // a surrogate
    CHECK_THROWS_AS(lz_compress_base64("\xC0\xAF"), std::invalid_argument);      // overlong
}

TEST_CASE("lzstring: bad base64 characters are reported with their byte offset") {
    const std::string lz = slurp(testutil::data("corpus/leap/wave.json.lz"));
    for (std::size_t pos : {std::size_t{0}, std::size_t{1}, std::size_t{777}, lz.size() / 2, lz.size() - 5}) {
        for (char bad : {'!', '-', '_', '.', '\x80', '\0', '\xFF'}) {
            std::string s = lz;
            s[pos] = bad;
            CAPTURE(pos);
            CAPTURE(static_cast<int>(static_cast<unsigned char>(bad)));
            try {
                (void)lz_decompress_base64(s);
                FAIL("accepted a bad character");
            } catch (const std::invalid_argument& e) {
                const std::string what = e.what();
                CHECK(what.find("offset " + std::to_string(pos)) != std::string::npos);
            }
        }
    }
    // Data after '=' padding.
    CHECK_THROWS_AS(lz_decompress_base64("QAA=QAA="), std::invalid_argument);
}

TEST_CASE("lzstring: truncated streams are rejected") {
    const std::string lz = slurp(testutil::data("corpus/leap/pinch-57fps.json.lz"));
    const std::string full = lz_decompress_base64(lz);
    int rejected = 0;
    for (std::size_t cut = 0; cut < lz.size(); cut += (cut < 64 ? 1 : 1531)) {
        std::string out;
        if (try_decode(lz.substr(0, cut), &out) == Outcome::Rejected) {
            ++rejected;
        } else {
            CHECK_MESSAGE(out == full, "a truncated stream decoded to something else, cut at ", cut);
        }
    }
    // Only cuts inside the final zero padding may still decode fully.
    for (std::size_t drop = 1; drop <= 12; ++drop) {
        std::string out;
        if (try_decode(lz.substr(0, lz.size() - drop), &out) == Outcome::Decoded) CHECK(out == full);
    }
    CHECK(rejected > 200);
    try {
        (void)lz_decompress_base64(lz.substr(0, 1000));
        FAIL("truncated stream accepted");
    } catch (const std::invalid_argument& e) {
        CHECK(std::string(e.what()).find("offset 1000") != std::string::npos);
    }
    CHECK_THROWS_AS(lz_decompress_base64("Q"), std::invalid_argument);
}

TEST_CASE("lzstring: random and mutated input never crashes") {
    std::mt19937 rng(12345);
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::uniform_int_distribution<int> ch64(0, 63), byte(0, 255);
    std::uniform_int_distribution<std::size_t> len(0, 400);
    int decoded = 0, rejected = 0;

    // Random text over the base64 alphabet: reaches the dictionary decoder.
    for (int i = 0; i < 20000; ++i) {
        std::string s(len(rng), 'A');
        for (auto& c : s) c = alphabet[ch64(rng)];
        (try_decode(s) == Outcome::Decoded ? decoded : rejected)++;
    }
    // Random bytes of any value.
    for (int i = 0; i < 5000; ++i) {
        std::string s(len(rng), '\0');
        for (auto& c : s) c = static_cast<char>(byte(rng));
        (try_decode(s) == Outcome::Decoded ? decoded : rejected)++;
    }
    // Valid streams with characters replaced, dropped or inserted.
    const std::string text = random_text(rng, 2000);
    const std::string good = lz_compress_base64(text);
    std::uniform_int_distribution<std::size_t> at(0, good.size() - 1);
    for (int i = 0; i < 5000; ++i) {
        std::string s = good;
        for (int k = 0, n = 1 + i % 4; k < n; ++k) {
            std::size_t p = at(rng) % s.size();
            switch (i % 3) {
                case 0:
                    s[p] = alphabet[ch64(rng)];
                    break;
                case 1:
                    s.erase(p, 1);
                    break;
                default:
                    s.insert(p, 1, alphabet[ch64(rng)]);
                    break;
            }
        }
        (try_decode(s) == Outcome::Decoded ? decoded : rejected)++;
    }
    MESSAGE("random/mutated inputs: ", decoded, " decoded, ", rejected, " rejected");
    CHECK(rejected > 0);
    CHECK(decoded + rejected == 30000);
}
