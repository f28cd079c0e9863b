// The .take format: record packing, the chunked writer thread and the
// recovering reader (take_file.hpp, docs/take-format.md).
//
// Sections: 1 record packing, 2 byte helpers and the header, 3 writer,
// 4 reader.
#include "formats/take/take_file.hpp"

#include "formats/leap/leap_recording.hpp"
#include "solve/metacarpals.hpp"

#include "util/error.hpp"
#include "util/io_util.hpp"
#include "util/json_number.hpp"
#include "util/text_limits.hpp"

#include <zlib.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <stdexcept>

static_assert(std::endian::native == std::endian::little, "the take format is little-endian; add byte swapping");

namespace rosemotion {

using json = nlohmann::json;

// ---- 1. record packing -----------------------------------------------------------

Frame at_take_precision(const Frame& frame) {
    TakeFrameRecord h = encode_frame_header(frame);
    TakeHandRecord hands[kTakeMaxHands];
    for (int i = 0; i < h.hand_count; ++i) encode_hand(frame.hands[static_cast<std::size_t>(i)], hands[i]);
    return decode_frame(h, hands);
}

Take at_take_precision(const Take& take) {
    Take t;
    t.info = take.info;
    t.frames.reserve(take.frames.size());
    for (const Frame& f : take.frames) t.frames.push_back(at_take_precision(f));
    return t;
}

// ---- 2. byte helpers and the header ------------------------------------------------

namespace {

std::uint32_t crc(const void* p, std::size_t n, std::uint32_t seed = 0) {
    const auto* b = static_cast<const Bytef*>(p);
    uLong c = seed;
    while (n > 0) {  // zlib takes uInt lengths
        uInt step = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
        c = crc32(c, b, step);
        b += step;
        n -= step;
    }
    return static_cast<std::uint32_t>(c);
}

template <class T>
T load(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
template <class T>
void store(char* p, T v) {
    std::memcpy(p, &v, sizeof v);
}

json metadata_json(const TakeMetadata& m) {
    json j{{"source", m.source},
           {"device", m.device},
           {"hand", m.hand},
           {"fps_setting", m.fps_setting},
           {"nominal_rate_hz", m.nominal_rate_hz},
           {"start_unix_us", m.start_unix_us},
           {"start_time", m.start_time},
           {"host", m.host},
           {"writer", m.writer}};
    if (m.carpals_estimated) j["carpals_estimated"] = true;
    return j;
}

std::string header_bytes(const TakeMetadata& m) {
    std::string meta = metadata_json(m).dump();
    std::string h(kTakeHeaderSize, '\0');
    std::memcpy(h.data(), kTakeMagic, 8);
    store<std::uint16_t>(h.data() + 8, kTakeFormatVersion);
    store<std::uint16_t>(h.data() + 10, static_cast<std::uint16_t>(kTakeHeaderSize));
    store<std::uint32_t>(h.data() + 12, sizeof(TakeFrameRecord));
    store<std::uint32_t>(h.data() + 16, sizeof(TakeHandRecord));
    store<std::uint32_t>(h.data() + 20, static_cast<std::uint32_t>(meta.size()));
    store<std::int64_t>(h.data() + 24, m.start_unix_us);
    // 32..59 reserved (zero)
    std::uint32_t c = crc(h.data(), 60);
    c = crc(meta.data(), meta.size(), c);
    store<std::uint32_t>(h.data() + 60, c);
    return h + meta;
}

std::string chunk_header(TakeChunkType type, const std::string& payload, std::uint32_t count) {
    std::string h(kTakeChunkHeaderSize, '\0');
    store<std::uint32_t>(h.data(), kTakeChunkMarker);
    store<std::uint16_t>(h.data() + 4, static_cast<std::uint16_t>(type));
    store<std::uint32_t>(h.data() + 8, static_cast<std::uint32_t>(payload.size()));
    store<std::uint32_t>(h.data() + 12, count);
    store<std::uint32_t>(h.data() + 16, crc(payload.data(), payload.size()));
    store<std::uint32_t>(h.data() + 20, crc(h.data(), 20));
    return h;
}

void write_all(int fd, const char* p, std::size_t n, const std::string& path) {
    while (n > 0) {
        ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
        p += w;
        n -= static_cast<std::size_t>(w);
    }
}

}  // namespace

std::int64_t unix_time_us() {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

std::string iso8601_utc(std::int64_t unix_us) {
    std::time_t s = static_cast<std::time_t>(unix_us / 1000000);
    std::tm tm{};
    gmtime_r(&s, &tm);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06lldZ", tm.tm_year + 1900, tm.tm_mon + 1,
                  tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<long long>(unix_us % 1000000));
    return buf;
}

// ---- 3. writer -----------------------------------------------------------------------

TakeWriter::TakeWriter(const std::string& path, const TakeMetadata& metadata, TakeWriterOptions options)
    : path_(path), options_(options) {
    int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (options.overwrite ? O_TRUNC : O_EXCL);
    fd_ = ::open(path.c_str(), flags, 0644);
    if (fd_ < 0) {
        if (errno == EEXIST)
            throw std::runtime_error(path + " already exists (a take is never overwritten unless asked to)");
        throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
    }
    std::string h = header_bytes(metadata);
    try {
        write_all(fd_, h.data(), h.size(), path_);
    } catch (...) {
        ::close(fd_);
        ::unlink(path.c_str());
        throw;
    }
    ::fdatasync(fd_);
    bytes_written_ = static_cast<std::int64_t>(h.size());
    thread_ = std::thread([this] { thread_main(); });
}

TakeWriter::~TakeWriter() {
    if (!closed_) {
        try {
            TakeEnd e;
            e.stop_reason = "writer destroyed";
            close(e);
        } catch (...) {}
    }
}

void TakeWriter::append(const TakeFrameRecord& header, const TakeHandRecord* hands) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_frames_.append(reinterpret_cast<const char*>(&header), sizeof header);
    pending_frames_.append(reinterpret_cast<const char*>(hands), sizeof(TakeHandRecord) * header.hand_count);
    ++pending_frame_count_;
    ++frames_appended_;
    ++items_appended_;
    if (pending_frames_.size() > (4u << 20)) cv_.notify_one();
}

void TakeWriter::append(const Frame& frame) {
    TakeFrameRecord h = encode_frame_header(frame);
    TakeHandRecord hands[kTakeMaxHands];
    for (int i = 0; i < h.hand_count; ++i) encode_hand(frame.hands[static_cast<std::size_t>(i)], hands[i]);
    append(h, hands);
}

void TakeWriter::add_event(const TakeEvent& event) {
    std::string line = json{{"t", event.host_time_us}, {"text", event.text}}.dump() + "\n";
    std::lock_guard<std::mutex> lock(mutex_);
    pending_events_ += line;
    ++pending_event_count_;
    ++items_appended_;
}

void TakeWriter::flush() {
    std::unique_lock<std::mutex> lock(mutex_);
    const std::int64_t target = items_appended_;
    flush_requested_ = true;
    cv_.notify_one();
    flushed_cv_.wait(lock, [&] { return items_written_ >= target || stop_; });
}

std::int64_t TakeWriter::frames_appended() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_appended_;
}
std::int64_t TakeWriter::bytes_written() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return bytes_written_;
}

void TakeWriter::write_chunk(TakeChunkType type, const std::string& payload, std::uint32_t count) {
    // Header and payload in one write: a kill leaves either the whole chunk
    // or a torn tail, which the reader detects.
    std::string buf = chunk_header(type, payload, count);
    buf += payload;
    write_all(fd_, buf.data(), buf.size(), path_);
    std::lock_guard<std::mutex> lock(mutex_);
    bytes_written_ += static_cast<std::int64_t>(buf.size());
}

void TakeWriter::thread_main() {
    pthread_setname_np(pthread_self(), "rm-take-writer");
    using clock = std::chrono::steady_clock;
    auto last_sync = clock::now();
    std::string frames, events;
    for (;;) {
        std::uint32_t nframes = 0, nevents = 0;
        std::int64_t upto = 0;
        bool stop;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            cv_.wait_for(lock, std::chrono::milliseconds(options_.flush_period_ms),
                         [this] { return stop_ || flush_requested_ || pending_frames_.size() > (4u << 20); });
            flush_requested_ = false;
            frames.swap(pending_frames_);
            events.swap(pending_events_);
            nframes = pending_frame_count_;
            nevents = pending_event_count_;
            pending_frame_count_ = pending_event_count_ = 0;
            upto = items_appended_;
            stop = stop_;
        }
        try {
            if (nevents) write_chunk(TakeChunkType::Events, events, nevents);
            if (nframes) write_chunk(TakeChunkType::Frames, frames, nframes);
            if (clock::now() - last_sync > std::chrono::milliseconds(options_.sync_period_ms)) {
                ::fdatasync(fd_);
                last_sync = clock::now();
            }
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (error_.empty()) error_ = e.what();
        }
        frames.clear();
        events.clear();
        {
            std::lock_guard<std::mutex> lock(mutex_);
            items_written_ = upto;
        }
        flushed_cv_.notify_all();
        if (stop) return;
    }
}

void TakeWriter::close(const TakeEnd& end) {
    if (closed_) return;
    closed_ = true;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    cv_.notify_one();
    if (thread_.joinable()) thread_.join();
    std::string err;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        err = error_;
    }
    if (err.empty()) {
        json j{{"stop_reason", end.stop_reason},
               {"end_unix_us", end.end_unix_us ? end.end_unix_us : unix_time_us()},
               {"frames_from_source", end.frames_from_source},
               {"frames_recorded", end.frames_recorded},
               {"frames_dropped", end.frames_dropped},
               {"hands_dropped", end.hands_dropped},
               {"device", end.device}};
        try {
            write_chunk(TakeChunkType::End, j.dump(), 1);
            if (::fdatasync(fd_) != 0 && errno != EINVAL)
                throw std::runtime_error(path_ + ": sync failed: " + std::strerror(errno));
        } catch (const std::exception& e) {
            err = e.what();
        }
    }
    if (::close(fd_) != 0 && err.empty()) err = path_ + ": close failed: " + std::strerror(errno);
    fd_ = -1;
    if (!err.empty()) throw std::runtime_error(err);
}

// ---- 4. reader -------------------------------------------------------------------------

std::string TakeRecovery::summary() const {
    std::string s;
    if (closed && problems.empty()) {
        s = "complete take: " + std::to_string(frames) + " frames in " + std::to_string(good_chunks) + " chunks, " +
            std::to_string(file_bytes) + " bytes";
    } else {
        s = std::string(closed ? "damaged take"
                               : "interrupted take (not closed: the recording was killed or is "
                                 "still running)") +
            ": recovered " + std::to_string(frames) + " frames from " + std::to_string(good_chunks) + " good chunks (" +
            std::to_string(bytes_used) + " of " + std::to_string(file_bytes) + " bytes)";
        if (bad_chunks) s += ", " + std::to_string(bad_chunks) + " damaged chunk(s) skipped";
    }
    return s;
}

bool file_is_take(const std::string& path) {
    char magic[8] = {};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    const bool ok = std::fread(magic, 1, 8, f) == 8 && std::memcmp(magic, kTakeMagic, 8) == 0;
    std::fclose(f);
    return ok;
}

bool is_take_file(std::string_view bytes) { return bytes.size() >= 8 && std::memcmp(bytes.data(), kTakeMagic, 8) == 0; }

namespace {

// An integer member of an events or end chunk's JSON: 0 when missing or
// null; a value that is not an integer fitting int64 (1e30) is a bad chunk
// (a json::exception, as for other malformed JSON there).
std::int64_t int_value(const json& j, const char* key) {
    const auto it = j.find(key);
    return it == j.end() || it->is_null() ? 0 : json_integer_at<std::int64_t>(*it, key);
}

struct ChunkHeader {
    std::uint32_t marker;
    std::uint16_t type;
    std::uint32_t size, count, payload_crc, header_crc;
};

ChunkHeader read_chunk_header(const char* p) {
    ChunkHeader h;
    h.marker = load<std::uint32_t>(p);
    h.type = load<std::uint16_t>(p + 4);
    h.size = load<std::uint32_t>(p + 8);
    h.count = load<std::uint32_t>(p + 12);
    h.payload_crc = load<std::uint32_t>(p + 16);
    h.header_crc = load<std::uint32_t>(p + 20);
    return h;
}

bool header_ok(const char* p) {
    ChunkHeader h = read_chunk_header(p);
    return h.marker == kTakeChunkMarker && h.header_crc == crc(p, 20);
}

// Next offset >= from where a chunk header with a valid header CRC starts.
std::size_t resync(std::string_view b, std::size_t from) {
    const char m[4] = {'R', 'M', 'C', 'K'};
    for (std::size_t i = from; i + kTakeChunkHeaderSize <= b.size(); ++i) {
        const void* hit = std::memchr(b.data() + i, 'R', b.size() - i);
        if (!hit) break;
        i = static_cast<std::size_t>(static_cast<const char*>(hit) - b.data());
        if (i + kTakeChunkHeaderSize > b.size()) break;
        if (std::memcmp(b.data() + i, m, 4) == 0 && header_ok(b.data() + i)) return i;
    }
    return std::string::npos;
}

// Frames of one chunk payload (p, n bytes) that declares `count` frames,
// given to `sink` (header, hand records). Returns an empty string on success,
// else what is inconsistent; the payload is checked whole before the first
// frame is given, and the count against the payload before anything else (a
// frame takes at least sizeof(TakeFrameRecord) bytes).
// What the hand records of a take say about the whole take.
struct RecordFacts {
    bool arm_missing = false;        ///< some hand has fingers but no arm data
    bool carpals_estimated = false;  ///< some hand's carpal bases were estimated (flag bit 4)
};

template <class Sink>
std::string parse_frames(const char* p, std::size_t n, std::uint32_t count, RecordFacts& facts, Sink&& sink) {
    const std::size_t most = n / sizeof(TakeFrameRecord);
    if (count > most)
        return "declares " + std::to_string(count) + " frames but its " + std::to_string(n) +
               " payload bytes hold at most " + std::to_string(most) + " (" + std::to_string(sizeof(TakeFrameRecord)) +
               " bytes per frame at least)";
    std::size_t at = 0;
    std::uint32_t frames = 0;
    while (at < n) {
        if (n - at < sizeof(TakeFrameRecord))
            return "frame " + std::to_string(frames + 1) + " is cut short by the end of the payload";
        TakeFrameRecord h = load<TakeFrameRecord>(p + at);
        at += sizeof h;
        if (h.hand_count > kTakeMaxHands)
            return "frame " + std::to_string(frames + 1) + " has " + std::to_string(h.hand_count) + " hands (at most " +
                   std::to_string(kTakeMaxHands) + ")";
        if (n - at < h.hand_count * sizeof(TakeHandRecord))
            return "the hands of frame " + std::to_string(frames + 1) + " are cut short by the end of the payload";
        at += h.hand_count * sizeof(TakeHandRecord);
        ++frames;
    }
    if (frames != count)
        return "declares " + std::to_string(count) + " frames but its payload holds " + std::to_string(frames);
    TakeHandRecord hands[kTakeMaxHands];
    for (at = 0; at < n;) {
        TakeFrameRecord h = load<TakeFrameRecord>(p + at);
        at += sizeof h;
        const int hands_here = std::min<int>(h.hand_count, kTakeMaxHands);  // checked above
        for (int i = 0; i < hands_here; ++i) {
            std::memcpy(&hands[i], p + at, sizeof(TakeHandRecord));
            at += sizeof(TakeHandRecord);
            facts.arm_missing = facts.arm_missing || ((hands[i].flags & 1) && !(hands[i].flags & 2));
            facts.carpals_estimated = facts.carpals_estimated || (hands[i].flags & 16) != 0;
        }
        sink(h, hands);
    }
    return {};
}

std::string at(std::size_t offset) { return "byte " + std::to_string(offset); }

// The file header and metadata into c.metadata; any problem here is fatal,
// with its location. Returns the format version; `meta_size` the metadata's
// length (the first chunk starts at kTakeHeaderSize + meta_size).
std::uint16_t parse_take_header(std::string_view b, const std::string& name, TakeFileContents& c,
                                std::uint32_t& meta_size_out) {
    if (b.size() < 8 || std::memcmp(b.data(), kTakeMagic, 8) != 0)
        throw InputError(name, "not a rosemotion take: bad magic at byte 0 (expected \\x89RMTAKE\\n)");
    if (b.size() < kTakeHeaderSize)
        throw InputError(name, "truncated take header: the file has " + std::to_string(b.size()) +
                                   " bytes, the header needs " + std::to_string(kTakeHeaderSize));
    const std::uint16_t version = load<std::uint16_t>(b.data() + 8);
    if (version == 0) throw InputError(name, "bad take format version 0 at byte 8");
    if (version > kTakeFormatVersion)
        throw InputError(name, "written by a newer version of rosemotion (take format version " +
                                   std::to_string(version) + " at byte 8; this build reads up to version " +
                                   std::to_string(kTakeFormatVersion) + "): update rosemotion to read it");
    const std::uint16_t header_size = load<std::uint16_t>(b.data() + 10);
    const std::uint32_t frame_size = load<std::uint32_t>(b.data() + 12);
    const std::uint32_t hand_size = load<std::uint32_t>(b.data() + 16);
    const std::uint32_t meta_size = load<std::uint32_t>(b.data() + 20);
    if (header_size != kTakeHeaderSize)
        throw InputError(name, "take header size " + std::to_string(header_size) + " at byte 10, expected " +
                                   std::to_string(kTakeHeaderSize) + " for format version " + std::to_string(version));
    if (frame_size != sizeof(TakeFrameRecord))
        throw InputError(name, "frame record size " + std::to_string(frame_size) + " at byte 12, expected " +
                                   std::to_string(sizeof(TakeFrameRecord)));
    if (hand_size != sizeof(TakeHandRecord))
        throw InputError(name, "hand record size " + std::to_string(hand_size) + " at byte 16, expected " +
                                   std::to_string(sizeof(TakeHandRecord)));
    if (meta_size > b.size() - kTakeHeaderSize)
        throw InputError(name, "truncated take header: metadata of " + std::to_string(meta_size) +
                                   " bytes (byte 20) runs past the end of the file at byte " +
                                   std::to_string(b.size()));
    std::uint32_t hc = crc(b.data(), 60);
    hc = crc(b.data() + kTakeHeaderSize, meta_size, hc);
    if (hc != load<std::uint32_t>(b.data() + 60))
        throw InputError(name, "take header checksum mismatch (bytes 0-" +
                                   std::to_string(kTakeHeaderSize + meta_size - 1) + "): the header is damaged");
    try {
        check_json_nesting(b.substr(kTakeHeaderSize, meta_size), name);
        json m = json::parse(b.substr(kTakeHeaderSize, meta_size));
        auto str = [&](const char* k) { return m.contains(k) && m[k].is_string() ? m[k].get<std::string>() : ""; };
        auto num = [&](const char* k) { return m.contains(k) && m[k].is_number() ? m[k].get<double>() : 0.0; };
        c.metadata.source = str("source");
        c.metadata.device = str("device");
        c.metadata.hand = str("hand");
        c.metadata.fps_setting = num("fps_setting");
        c.metadata.nominal_rate_hz = num("nominal_rate_hz");
        c.metadata.start_unix_us =
            m.contains("start_unix_us") ? json_integer<std::int64_t>(m["start_unix_us"]).value_or(0) : 0;
        c.metadata.start_time = str("start_time");
        c.metadata.host = str("host");
        c.metadata.writer = str("writer");
        c.metadata.carpals_estimated = m.contains("carpals_estimated") && m["carpals_estimated"].is_boolean() &&
                                       m["carpals_estimated"].get<bool>();
    } catch (const json::exception& e) {
        throw InputError(name, std::string("take metadata (byte 64) is not valid JSON: ") + e.what());
    }

    meta_size_out = meta_size;
    return version;
}

// What the reader found, for the user: format, source, device, and warnings
// for recovered damage, dropped frames or hands and estimated arms.
// `facts`: what the hand records say (estimated arms, estimated carpal bases).
void describe_take(TakeFileContents& c, std::uint16_t version, const std::string& name, const RecordFacts& facts) {
    const TakeRecovery& rec = c.recovery;
    TakeInfo& info = c.take.info;
    info.format = "rosemotion take (format version " + std::to_string(version) + ")";
    info.source = name;
    const std::string& dev = c.end && !c.end->device.empty() ? c.end->device : c.metadata.device;
    info.device = c.metadata.source + (dev.empty() ? "" : " (" + dev + ")");
    info.declared_frame_rate = c.metadata.nominal_rate_hz;
    info.declared_frames = c.end ? c.end->frames_recorded : -1;
    if (!rec.closed || !rec.problems.empty()) {
        info.warnings.push_back(rec.summary());
        for (auto& p : rec.problems) info.warnings.push_back(p);
    }
    if (c.end && c.end->frames_recorded != rec.frames && rec.problems.empty())
        info.warnings.push_back("the end chunk counts " + std::to_string(c.end->frames_recorded) +
                                " recorded frames, the file holds " + std::to_string(rec.frames));
    if (c.end && c.end->frames_dropped > 0)
        info.warnings.push_back(std::to_string(c.end->frames_dropped) +
                                " frames from the source were dropped during capture (the consumer fell behind)");
    if (c.end && c.end->hands_dropped > 0)
        info.warnings.push_back(std::to_string(c.end->hands_dropped) + " hands beyond " +
                                std::to_string(kTakeMaxHands) + " per frame were not recorded");
    // The metadata (a take saved by the editor) or the records (a take
    // recorded from a replay or a live stream of such frames) say so.
    if (c.metadata.carpals_estimated || facts.carpals_estimated) {
        info.carpals_estimated = true;
        info.warnings.push_back(kCarpalsEstimatedNote);
    }
    if (facts.arm_missing) {
        info.arm_estimated = true;
        info.warnings.push_back("no arm data in some frames: the arm is estimated there (docs/skeleton.md 6.1)");
    }
}

// The reader; frames go to `store` when given (c.take.frames stays empty),
// else into c.take.frames.
TakeFileContents parse_take(std::string_view b, const std::string& name, FrameStore::Builder* store,
                            const std::function<void(std::size_t)>& consumed = {}) {
    TakeFileContents c;
    RecordFacts facts;
    TakeRecovery& rec = c.recovery;
    rec.file_bytes = static_cast<std::int64_t>(b.size());
    std::uint32_t meta_size = 0;
    const std::uint16_t version = parse_take_header(b, name, c, meta_size);

    // ---- chunks: damage is skipped and reported
    std::size_t pos = kTakeHeaderSize + meta_size;
    rec.bytes_used = static_cast<std::int64_t>(pos);
    while (pos < b.size()) {
        if (b.size() - pos < kTakeChunkHeaderSize || !header_ok(b.data() + pos)) {
            std::size_t next = resync(b, pos + 1);
            if (next == std::string::npos) {
                if (b.size() - pos < kTakeChunkHeaderSize ||
                    read_chunk_header(b.data() + pos).marker == kTakeChunkMarker)
                    rec.problems.push_back("torn tail at " + at(pos) + ": the last " + std::to_string(b.size() - pos) +
                                           " bytes are an incomplete chunk header and were dropped");
                else
                    rec.problems.push_back("unreadable bytes " + std::to_string(pos) + "-" +
                                           std::to_string(b.size() - 1) + " (no valid chunk header): dropped");
                break;
            }
            rec.problems.push_back("damaged chunk header at " + at(pos) + ": bytes " + std::to_string(pos) + "-" +
                                   std::to_string(next - 1) + " skipped, resynchronised on the chunk at " + at(next));
            ++rec.bad_chunks;
            pos = next;
            continue;
        }
        ChunkHeader h = read_chunk_header(b.data() + pos);
        const std::size_t payload = pos + kTakeChunkHeaderSize;
        if (h.size > b.size() - payload) {
            rec.problems.push_back("torn tail at " + at(pos) + ": the last chunk (" + std::to_string(h.count) +
                                   (h.type == 1 ? " frames" : " items") + ") has " +
                                   std::to_string(b.size() - payload) + " of its " + std::to_string(h.size) +
                                   " payload bytes; dropped");
            break;
        }
        const char* p = b.data() + payload;
        bool ok = crc(p, h.size) == h.payload_crc;
        if (ok && h.type == static_cast<std::uint16_t>(TakeChunkType::Frames)) {
            // The checksum holds, so the writer meant these bytes: a payload
            // that contradicts its own header is not torn-write damage to skip
            // but a file this reader must not guess about.
            std::string bad;
            if (store)
                bad = parse_frames(p, h.size, h.count, facts,
                                   [&](const TakeFrameRecord& fr, const TakeHandRecord* hr) { store->add(fr, hr); });
            else
                bad = parse_frames(p, h.size, h.count, facts, [&](const TakeFrameRecord& fr, const TakeHandRecord* hr) {
                    c.take.frames.push_back(decode_frame(fr, hr));
                });
            if (!bad.empty()) throw InputError(name, "frames chunk at " + at(pos) + " " + bad);
            rec.frames += h.count;
        } else if (ok && h.type == static_cast<std::uint16_t>(TakeChunkType::Events)) {
            std::string_view text(p, h.size);
            std::size_t s = 0;
            while (s < text.size()) {
                std::size_t e = text.find('\n', s);
                if (e == std::string_view::npos) e = text.size();
                try {
                    if (json_nesting_beyond(text.substr(s, e - s)) != std::string_view::npos)
                        throw InputError(name, "event JSON nested too deep in the chunk at " + at(pos));
                    json j = json::parse(text.substr(s, e - s));
                    c.events.push_back({int_value(j, "t"), j.value("text", std::string())});
                } catch (const json::exception&) {
                    ok = false;
                }
                s = e + 1;
            }
        } else if (ok && h.type == static_cast<std::uint16_t>(TakeChunkType::End)) {
            try {
                if (json_nesting_beyond(std::string_view(p, h.size)) != std::string_view::npos)
                    throw InputError(name, "end chunk JSON nested too deep at " + at(pos));
                json j = json::parse(std::string_view(p, h.size));
                TakeEnd e;
                e.stop_reason = j.value("stop_reason", std::string());
                e.end_unix_us = int_value(j, "end_unix_us");
                e.frames_from_source = int_value(j, "frames_from_source");
                e.frames_recorded = int_value(j, "frames_recorded");
                e.frames_dropped = int_value(j, "frames_dropped");
                e.hands_dropped = int_value(j, "hands_dropped");
                e.device = j.value("device", std::string());
                c.end = e;
                rec.closed = true;
            } catch (const json::exception&) {
                ok = false;
            }
        } else if (ok) {
            // A chunk type from a later minor revision: skip it whole.
            rec.problems.push_back("unknown chunk type " + std::to_string(h.type) + " at " + at(pos) + " skipped");
        }
        if (ok) {
            ++rec.good_chunks;
            rec.bytes_used += static_cast<std::int64_t>(kTakeChunkHeaderSize + h.size);
        } else {
            ++rec.bad_chunks;
            rec.problems.push_back("chunk at " + at(pos) + " (" + std::to_string(h.count) +
                                   (h.type == 1 ? " frames, " : " items, ") + std::to_string(h.size) +
                                   " payload bytes) fails its checksum: skipped");
        }
        pos = payload + h.size;
        if (consumed) consumed(pos);
    }

    describe_take(c, version, name, facts);
    return c;
}

}  // namespace

TakeFileContents parse_take_file(std::string_view bytes, const std::string& name) {
    return parse_take(bytes, name, nullptr);
}

TakeFileContents read_take_file(const std::string& path) { return parse_take_file(read_file(path), path); }

std::shared_ptr<const FrameStore> parse_take_file_store(std::string_view bytes, const std::string& name,
                                                        TakeFileContents* contents) {
    FrameStore::Builder builder(FrameStore::Precision::Float);
    // Upper bound of the frame count from the size: one hand a frame.
    builder.reserve(bytes.size() / (sizeof(TakeFrameRecord) + sizeof(TakeHandRecord)) + 1,
                    bytes.size() / (sizeof(TakeFrameRecord) + sizeof(TakeHandRecord)) + 1);
    TakeFileContents c = parse_take(bytes, name, &builder);
    builder.set_info(std::move(c.take.info));
    if (contents) *contents = std::move(c);
    return builder.finish();
}

namespace {

// A read-only private mapping of a file whose pages are dropped from memory
// once the reader is past them, so a take is held once (in the store).
class MappedFile {
public:
    explicit MappedFile(const std::string& path) {
        int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
        struct stat st {};
        if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0) {
            ::close(fd);
            return;  // not mappable: the caller reads it the ordinary way
        }
        void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
        ::close(fd);
        if (p == MAP_FAILED) return;
        ::madvise(p, static_cast<std::size_t>(st.st_size), MADV_SEQUENTIAL);
        data_ = static_cast<const char*>(p);
        size_ = static_cast<std::size_t>(st.st_size);
    }
    ~MappedFile() {
        if (data_) ::munmap(const_cast<char*>(data_), size_);
    }
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    bool ok() const { return data_ != nullptr; }
    std::string_view bytes() const { return {data_, size_}; }
    /// Drops the whole pages before `offset` from memory (they read back from
    /// the file if touched again).
    void release_before(std::size_t offset) {
        const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
        std::size_t end = offset / page * page;
        if (end > released_) {
            ::madvise(const_cast<char*>(data_) + released_, end - released_, MADV_DONTNEED);
            released_ = end;
        }
    }

private:
    const char* data_ = nullptr;
    std::size_t size_ = 0;
    std::size_t released_ = 0;
};

}  // namespace

std::shared_ptr<const FrameStore> read_take_file_store(const std::string& path, TakeFileContents* contents) {
    {
        MappedFile map(path);
        if (map.ok()) {
            const std::size_t records = map.bytes().size() / (sizeof(TakeFrameRecord) + sizeof(TakeHandRecord)) + 1;
            FrameStore::Builder builder(FrameStore::Precision::Float);
            builder.reserve(records, records);
            TakeFileContents c = parse_take(map.bytes(), path, &builder, [&](std::size_t pos) {
                if (pos >= (std::size_t{1} << 22)) map.release_before(pos - (std::size_t{1} << 20));
            });
            builder.set_info(c.take.info);
            if (contents) {
                c.take.frames.clear();
                *contents = std::move(c);
            }
            return builder.finish();
        }
    }
    return parse_take_file_store(read_file(path), path, contents);
}

}  // namespace rosemotion
