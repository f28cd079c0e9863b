// lz-string 1.3.3 compressToBase64 / decompressFromBase64 (docs/recording.md 2.3),
// written from the algorithm description.
//
// Stream layout: the compressor writes bits MSB-first into 16-bit units, and
// base64 encodes those units as big-endian byte pairs (standard alphabet, '='
// padding). Inside the bit stream each value of n bits is written LSB-first.
// Codes: 0 = next 8 bits are a new literal unit, 1 = next 16 bits are a new
// literal unit, 2 = end of stream, >= 3 = a dictionary entry. The code width
// starts at 2 bits for the first code and 3 after it, and grows by one bit
// whenever the "enlargeIn" counter runs out.
//
// Decoder design: every dictionary entry is a substring of the output so far
// (a literal is output the moment it is defined; w + entry[0] is exactly the
// output span starting at w), so an entry is stored as (start, length) into
// the UTF-16 output and copied from there. Bits are read through a 64-bit
// window, so a code costs a few instructions rather than a loop per bit.

#include "formats/leap/lzstring.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace rosemotion {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// Decoded output larger than this many UTF-16 units is treated as a corrupt
// stream (a crafted stream can grow quadratically; real recordings are a few MB).
constexpr std::size_t kMaxOutputUnits = std::size_t{1} << 28;

constexpr bool is_space(unsigned char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// 0..63 for alphabet characters, 64 for '=', 65 for whitespace, 255 otherwise.
constexpr std::array<std::uint8_t, 256> make_decode_table() {
    std::array<std::uint8_t, 256> t{};
    for (auto& v : t) v = 255;
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(kAlphabet[i])] = static_cast<std::uint8_t>(i);
    t[static_cast<unsigned char>('=')] = 64;
    for (int c = 0; c < 256; ++c)
        if (is_space(static_cast<unsigned char>(c))) t[static_cast<std::size_t>(c)] = 65;
    return t;
}
constexpr std::array<std::uint8_t, 256> kDecode = make_decode_table();

constexpr std::array<std::uint8_t, 256> make_reverse_table() {
    std::array<std::uint8_t, 256> t{};
    for (int i = 0; i < 256; ++i) {
        int r = 0;
        for (int b = 0; b < 8; ++b)
            if (i & (1 << b)) r |= 1 << (7 - b);
        t[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(r);
    }
    return t;
}
constexpr std::array<std::uint8_t, 256> kReverse = make_reverse_table();

inline std::uint32_t reverse32(std::uint32_t v) {
    return (std::uint32_t{kReverse[v & 0xff]} << 24) | (std::uint32_t{kReverse[(v >> 8) & 0xff]} << 16) |
           (std::uint32_t{kReverse[(v >> 16) & 0xff]} << 8) | std::uint32_t{kReverse[v >> 24]};
}

[[noreturn]] void fail(std::size_t offset, const std::string& what) {
    throw std::invalid_argument("lz-string: " + what + " at byte offset " + std::to_string(offset));
}

// Base64 text with whitespace removed, decoded to bytes, plus what is needed
// to map a bit position back to a byte offset of the original text.
struct Payload {
    std::vector<std::uint8_t> bytes;  // followed by 8 zero bytes of slack for the bit window
    std::size_t bit_limit = 0;        // usable bits: whole 16-bit units only (as lz-string 1.3.3)
    bool had_space = false;
};

Payload decode_base64(std::string_view in) {
    Payload p;
    p.bytes.resize(in.size() / 4 * 3 + 16);
    std::uint8_t* out = p.bytes.data();
    std::size_t nb = 0;
    std::uint32_t acc = 0;
    int nsext = 0;        // sextets in acc
    bool padded = false;  // saw '='
    const auto* s = reinterpret_cast<const unsigned char*>(in.data());
    for (std::size_t i = 0; i < in.size(); ++i) {
        std::uint8_t v = kDecode[s[i]];
        if (v < 64) {
            if (padded) fail(i, "base64 data after '=' padding");
            acc = (acc << 6) | v;
            if (++nsext == 4) {
                out[nb++] = static_cast<std::uint8_t>(acc >> 16);
                out[nb++] = static_cast<std::uint8_t>(acc >> 8);
                out[nb++] = static_cast<std::uint8_t>(acc);
                acc = 0;
                nsext = 0;
            }
        } else if (v == 64) {
            padded = true;
        } else if (v == 65) {
            p.had_space = true;
        } else {
            fail(i, "invalid base64 character (code " + std::to_string(s[i]) + ")");
        }
    }
    // A partial group of k sextets carries floor(6k / 8) whole bytes.
    if (nsext == 1) fail(in.size(), "truncated base64 (a lone final character)");
    if (nsext == 2) {
        out[nb++] = static_cast<std::uint8_t>(acc >> 4);
    } else if (nsext == 3) {
        out[nb++] = static_cast<std::uint8_t>(acc >> 10);
        out[nb++] = static_cast<std::uint8_t>(acc >> 2);
    }
    p.bit_limit = nb / 2 * 16;
    p.bytes.resize(nb + 8);
    std::memset(p.bytes.data() + nb, 0, 8);
    return p;
}

// Byte offset in `in` of the base64 character holding bit `bit` of the
// payload (in.size() when past the end).
std::size_t offset_of_bit(std::string_view in, const Payload& p, std::size_t bit) {
    std::size_t sextet = bit / 6;
    if (!p.had_space) {
        // Without whitespace, sextet k is character k (padding comes last).
        return sextet < in.size() ? sextet : in.size();
    }
    std::size_t seen = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
        if (kDecode[static_cast<unsigned char>(in[i])] < 64) {
            if (seen == sextet) return i;
            ++seen;
        }
    }
    return in.size();
}

class BitReader {
public:
    explicit BitReader(const Payload& p) : data_(p.bytes.data()), limit_(p.bit_limit) {}

    /// True if `n` more bits are available.
    bool has(unsigned n) const { return pos_ + n <= limit_; }
    std::size_t pos() const { return pos_; }

    /// Reads an n-bit value (n <= 32) assembled LSB-first from an MSB-first stream.
    /// The caller checks has(n) first.
    std::uint32_t read(unsigned n) {
        std::uint64_t w;
        std::memcpy(&w, data_ + (pos_ >> 3), 8);
        w = __builtin_bswap64(w) << (pos_ & 7);          // big-endian window (GCC/Clang builtin)
        auto top = static_cast<std::uint32_t>(w >> 32);  // next 32 stream bits, first at bit 31
        pos_ += n;
        std::uint32_t r = reverse32(top);  // first stream bit now at bit 0
        return n >= 32 ? r : (r & ((std::uint32_t{1} << n) - 1));
    }

private:
    const std::uint8_t* data_;
    std::size_t limit_;
    std::size_t pos_ = 0;
};

// Growable output of code units (char for the ASCII fast path, char16_t
// otherwise). Growth doubles, so an append is amortised O(1).
template <class Unit>
class OutBuf {
public:
    explicit OutBuf(std::size_t initial) : buf_(initial < 64 ? 64 : initial, Unit{}) {}
    std::size_t size() const { return n_; }
    void push(Unit c) {
        reserve(n_ + 1);
        buf_[n_++] = c;
    }
    /// Appends the `len` units starting at `start` (start < size(); the
    /// source may run into the appended part, as in the w + w[0] case).
    void copy_within(std::size_t start, std::size_t len) {
        reserve(n_ + len);
        Unit* d = buf_.data();
        if (start + len <= n_) {
            std::memcpy(d + n_, d + start, len * sizeof(Unit));
        } else {
            for (std::size_t k = 0; k < len; ++k) d[n_ + k] = d[start + k];
        }
        n_ += len;
    }
    /// The buffer, cut to the units written.
    std::basic_string<Unit> take() {
        buf_.resize(n_);
        return std::move(buf_);
    }

private:
    void reserve(std::size_t want) {
        // The caller keeps want <= kMaxOutputUnits; so does the doubling.
        if (want > buf_.size()) buf_.resize(std::max(want, std::min(buf_.size() * 2, kMaxOutputUnits)));
    }
    std::basic_string<Unit> buf_;
    std::size_t n_ = 0;
};

struct Span {
    std::uint32_t start;
    std::uint32_t len;
};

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

// UTF-16 to UTF-8. Surrogate pairs become one code point; a lone surrogate
// (possible in a JS string) becomes U+FFFD, as a JS TextEncoder would do.
std::string utf16_to_utf8(const char16_t* u, std::size_t n) {
    std::string out;
    std::size_t i = 0;
    while (i < n && u[i] < 0x80) ++i;  // fast path: the ASCII prefix (all of a JSON recording)
    out.resize(i);
    for (std::size_t k = 0; k < i; ++k) out[k] = static_cast<char>(u[k]);
    if (i == n) return out;
    out.reserve(n + (n - i) / 2);
    for (; i < n; ++i) {
        std::uint32_t c = u[i];
        if (c < 0x80) {
            out.push_back(static_cast<char>(c));
        } else if (c >= 0xD800 && c <= 0xDBFF && i + 1 < n && u[i + 1] >= 0xDC00 && u[i + 1] <= 0xDFFF) {
            std::uint32_t lo = u[++i];
            append_utf8(out, 0x10000 + ((c - 0xD800) << 10) + (lo - 0xDC00));
        } else if (c >= 0xD800 && c <= 0xDFFF) {
            append_utf8(out, 0xFFFD);
        } else {
            append_utf8(out, c);
        }
    }
    return out;
}

[[noreturn]] void bad(std::size_t at) {
    throw std::invalid_argument("lz-string: invalid UTF-8 at byte offset " + std::to_string(at));
}

// UTF-8 to UTF-16 code units; invalid UTF-8 throws with its byte offset.
std::vector<char16_t> utf8_to_utf16(std::string_view s) {
    std::vector<char16_t> u;
    u.reserve(s.size());
    const auto* b = reinterpret_cast<const unsigned char*>(s.data());
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n;) {
        unsigned c = b[i];
        if (c < 0x80) {
            u.push_back(static_cast<char16_t>(c));
            ++i;
            continue;
        }
        int extra;
        std::uint32_t cp, min;
        if ((c & 0xE0) == 0xC0) {
            extra = 1;
            cp = c & 0x1F;
            min = 0x80;
        } else if ((c & 0xF0) == 0xE0) {
            extra = 2;
            cp = c & 0x0F;
            min = 0x800;
        } else if ((c & 0xF8) == 0xF0) {
            extra = 3;
            cp = c & 0x07;
            min = 0x10000;
        } else
            bad(i);
        if (i + static_cast<std::size_t>(extra) >= n) bad(i);
        for (int k = 1; k <= extra; ++k) {
            unsigned cc = b[i + static_cast<std::size_t>(k)];
            if ((cc & 0xC0) != 0x80) bad(i);
            cp = (cp << 6) | (cc & 0x3F);
        }
        if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) bad(i);
        if (cp >= 0x10000) {
            cp -= 0x10000;
            u.push_back(static_cast<char16_t>(0xD800 + (cp >> 10)));
            u.push_back(static_cast<char16_t>(0xDC00 + (cp & 0x3FF)));
        } else {
            u.push_back(static_cast<char16_t>(cp));
        }
        i += static_cast<std::size_t>(extra) + 1;
    }
    return u;
}

// MSB-first bit sink into 16-bit units, values written LSB-first.
class BitWriter {
public:
    void write(std::uint32_t value, unsigned nbits) {
        for (unsigned i = 0; i < nbits; ++i) {
            val_ = static_cast<std::uint16_t>((val_ << 1) | (value & 1));
            value >>= 1;
            if (++pos_ == 16) {
                units_.push_back(val_);
                val_ = 0;
                pos_ = 0;
            }
        }
    }
    /// lz-string 1.3.3 flush: pad with zeros until a unit is emitted (a whole
    /// zero unit when already aligned).
    std::vector<std::uint16_t> finish() {
        do {
            val_ = static_cast<std::uint16_t>(val_ << 1);
            ++pos_;
        } while (pos_ < 16);
        units_.push_back(val_);
        val_ = 0;
        pos_ = 0;
        return std::move(units_);
    }

private:
    std::vector<std::uint16_t> units_;
    std::uint16_t val_ = 0;
    unsigned pos_ = 0;
};

// Runs the lz-string dictionary decoder over the payload into `out`.
// Returns false (Unit = char only) on the first literal outside ASCII: the
// caller then starts again with char16_t units.
template <class Unit>
bool decode_stream(std::string_view base64, const Payload& p, OutBuf<Unit>& out) {
    BitReader in(p);
    auto need = [&](unsigned n) {
        if (!in.has(n)) fail(base64.size(), "truncated lz-string stream (no end marker)");
    };
    auto fits = [](std::uint32_t v) { return sizeof(Unit) > 1 || v < 0x80; };

    // First code: 2 bits.
    need(2);
    std::size_t code_at = in.pos();
    std::uint32_t first = in.read(2);
    std::uint32_t c0 = 0;
    if (first == 0) {
        need(8);
        c0 = in.read(8);
    } else if (first == 1) {
        need(16);
        c0 = in.read(16);
    } else if (first == 2) {
        return true;
    } else {
        fail(offset_of_bit(base64, p, code_at), "corrupt lz-string stream (bad first code 3)");
    }
    if (!fits(c0)) return false;
    out.push(static_cast<Unit>(c0));

    std::vector<Span> dict;
    dict.reserve(p.bit_limit / 8 + 8);
    dict.resize(3, Span{0, 0});  // codes 0, 1, 2 are control codes
    dict.push_back(Span{0, 1});
    Span w{0, 1};  // the previous entry: always the last w.len units output
    std::uint32_t enlarge_in = 4;
    unsigned num_bits = 3;

    auto grow = [&] {
        if (enlarge_in == 0) {
            if (num_bits >= 32) fail(offset_of_bit(base64, p, in.pos()), "corrupt lz-string stream (code width)");
            enlarge_in = std::uint32_t{1} << num_bits;
            ++num_bits;
        }
    };
    auto room = [&](std::size_t len) {
        if (out.size() + len > kMaxOutputUnits)
            fail(offset_of_bit(base64, p, code_at), "corrupt lz-string stream (output too large)");
    };

    for (;;) {
        need(num_bits);
        code_at = in.pos();
        std::uint32_t c = in.read(num_bits);
        if (c == 2) return true;
        if (c < 2) {
            // New literal: it becomes an entry and is output at once.
            const unsigned width = c == 0 ? 8 : 16;
            need(width);
            const std::uint32_t lit = in.read(width);
            if (!fits(lit)) return false;
            const auto start = static_cast<std::uint32_t>(out.size());
            dict.push_back(Span{start, 1});
            --enlarge_in;
            grow();
            room(1);
            out.push(static_cast<Unit>(lit));
            dict.push_back(Span{w.start, w.len + 1});  // w + entry[0]
            --enlarge_in;
            w = Span{start, 1};
            grow();
            continue;
        }
        Span e;
        if (c < dict.size()) {
            e = dict[c];
        } else if (c == dict.size()) {
            e = Span{w.start, w.len + 1};  // w + w[0]
        } else {
            fail(offset_of_bit(base64, p, code_at), "corrupt lz-string stream (code " + std::to_string(c) +
                                                        " beyond dictionary size " + std::to_string(dict.size()) + ")");
        }
        room(e.len);
        const auto start = static_cast<std::uint32_t>(out.size());
        out.copy_within(e.start, e.len);
        dict.push_back(Span{w.start, w.len + 1});  // w + entry[0]: the span from w's start
        --enlarge_in;
        w = Span{start, e.len};
        grow();
    }
}

}  // namespace

std::string lz_decompress_base64(std::string_view base64) {
    const Payload p = decode_base64(base64);
    // JSON typically expands to 2.5-4 characters per payload byte.
    const std::size_t estimate = p.bit_limit / 2 + 64;
    {
        OutBuf<char> ascii(estimate);
        if (decode_stream(base64, p, ascii)) return ascii.take();
    }
    OutBuf<char16_t> wide(estimate);
    decode_stream(base64, p, wide);
    const std::u16string u = wide.take();
    return utf16_to_utf8(u.data(), u.size());
}

namespace {
// Base64 of 16-bit units as big-endian byte pairs, '=' padded (lz-string's
// compressToBase64 output).
std::string base64_of_units(const std::vector<std::uint16_t>& units) {
    std::vector<std::uint8_t> bytes;
    bytes.reserve(units.size() * 2);
    for (std::uint16_t u : units) {
        bytes.push_back(static_cast<std::uint8_t>(u >> 8));
        bytes.push_back(static_cast<std::uint8_t>(u & 0xff));
    }
    std::string b64;
    b64.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 3 <= bytes.size(); i += 3) {
        std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
        b64.push_back(kAlphabet[(v >> 18) & 63]);
        b64.push_back(kAlphabet[(v >> 12) & 63]);
        b64.push_back(kAlphabet[(v >> 6) & 63]);
        b64.push_back(kAlphabet[v & 63]);
    }
    if (bytes.size() - i == 1) {
        std::uint32_t v = std::uint32_t{bytes[i]} << 16;
        b64.push_back(kAlphabet[(v >> 18) & 63]);
        b64.push_back(kAlphabet[(v >> 12) & 63]);
        b64 += "==";
    } else if (bytes.size() - i == 2) {
        std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8);
        b64.push_back(kAlphabet[(v >> 18) & 63]);
        b64.push_back(kAlphabet[(v >> 12) & 63]);
        b64.push_back(kAlphabet[(v >> 6) & 63]);
        b64 += "=";
    }
    return b64;
}
}  // namespace

std::string lz_compress_base64(std::string_view utf8) {
    const std::vector<char16_t> s = utf8_to_utf16(utf8);

    // Single units get a code when first seen; `pending` marks those not yet
    // emitted as literals. Longer strings are keyed by (prefix code, unit).
    std::vector<std::int32_t> unit_code(65536, -1);
    std::vector<std::uint8_t> pending(65536, 0);
    std::unordered_map<std::uint64_t, std::uint32_t> dict;
    dict.reserve(s.size() / 2 + 16);

    BitWriter out;
    std::uint32_t dict_size = 3;
    std::uint32_t enlarge_in = 2;  // the first entry does not count
    unsigned num_bits = 2;
    auto grow = [&] {
        if (--enlarge_in == 0) {
            enlarge_in = std::uint32_t{1} << num_bits;
            ++num_bits;
        }
    };

    bool have_w = false;
    std::uint32_t w_code = 0;  // code of w
    bool w_single = false;     // w is one unit
    char16_t w_unit = 0;       // that unit, when w_single

    auto emit_w = [&] {
        if (w_single && pending[w_unit]) {
            if (w_unit < 256) {
                out.write(0, num_bits);
                out.write(w_unit, 8);
            } else {
                out.write(1, num_bits);
                out.write(w_unit, 16);
            }
            grow();
            pending[w_unit] = 0;
        } else {
            out.write(w_code, num_bits);
        }
        grow();
    };

    for (char16_t c : s) {
        if (unit_code[c] < 0) {
            unit_code[c] = static_cast<std::int32_t>(dict_size++);
            pending[c] = 1;
        }
        if (!have_w) {
            have_w = true;
            w_code = static_cast<std::uint32_t>(unit_code[c]);
            w_single = true;
            w_unit = c;
            continue;
        }
        const std::uint64_t key = (std::uint64_t{w_code} << 16) | c;
        auto it = dict.find(key);
        if (it != dict.end()) {
            w_code = it->second;
            w_single = false;
        } else {
            emit_w();
            dict.emplace(key, dict_size++);
            w_code = static_cast<std::uint32_t>(unit_code[c]);
            w_single = true;
            w_unit = c;
        }
    }
    if (have_w) emit_w();
    out.write(2, num_bits);
    const std::vector<std::uint16_t> units = out.finish();

    return base64_of_units(units);
}

}  // namespace rosemotion
