#include "edit/edit_file.hpp"

#include "util/error.hpp"
#include "util/io_util.hpp"
#include "util/json_number.hpp"
#include "util/text_limits.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>

namespace rosemotion {

using nlohmann::json;
namespace fs = std::filesystem;

// ---- XXH64 (xxHash's published algorithm; docs/edit-format.md 5) --------------------

namespace {

constexpr std::uint64_t P1 = 11400714785074694791ULL, P2 = 14029467366897019727ULL, P3 = 1609587929392839161ULL,
                        P4 = 9650029242287828579ULL, P5 = 2870177450012600261ULL;

inline std::uint64_t rotl(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
inline std::uint64_t read64(const unsigned char* p) {
    std::uint64_t v;
    std::memcpy(&v, p, 8);
    return v;  // little-endian host (x86-64, arm64)
}
inline std::uint32_t read32(const unsigned char* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}
inline std::uint64_t round64(std::uint64_t acc, std::uint64_t in) { return rotl(acc + in * P2, 31) * P1; }
inline std::uint64_t merge64(std::uint64_t acc, std::uint64_t v) { return (acc ^ round64(0, v)) * P1 + P4; }

/// Streaming XXH64.
class Xxh64 {
public:
    explicit Xxh64(std::uint64_t seed = 0) : v_{seed + P1 + P2, seed + P2, seed, seed - P1}, seed_(seed) {}
    void update(const unsigned char* p, std::size_t n) {
        total_ += n;
        if (buffered_) {
            std::size_t take = std::min(n, sizeof buf_ - buffered_);
            std::memcpy(buf_ + buffered_, p, take);
            buffered_ += take;
            p += take;
            n -= take;
            if (buffered_ < sizeof buf_) return;
            stripe(buf_);
            buffered_ = 0;
        }
        for (; n >= 32; p += 32, n -= 32) stripe(p);
        std::memcpy(buf_, p, n);
        buffered_ = n;
    }
    std::uint64_t digest() const {
        std::uint64_t h;
        if (total_ >= 32) {
            h = rotl(v_[0], 1) + rotl(v_[1], 7) + rotl(v_[2], 12) + rotl(v_[3], 18);
            for (std::uint64_t v : v_) h = merge64(h, v);
        } else {
            h = seed_ + P5;
        }
        h += total_;
        const unsigned char* p = buf_;
        std::size_t n = buffered_;
        for (; n >= 8; p += 8, n -= 8) h = rotl(h ^ round64(0, read64(p)), 27) * P1 + P4;
        if (n >= 4) {
            h = rotl(h ^ (static_cast<std::uint64_t>(read32(p)) * P1), 23) * P2 + P3;
            p += 4;
            n -= 4;
        }
        for (; n > 0; ++p, --n) h = rotl(h ^ (*p * P5), 11) * P1;
        h ^= h >> 33;
        h *= P2;
        h ^= h >> 29;
        h *= P3;
        h ^= h >> 32;
        return h;
    }

private:
    void stripe(const unsigned char* p) {
        for (int i = 0; i < 4; ++i) v_[i] = round64(v_[i], read64(p + 8 * i));
    }
    std::uint64_t v_[4];
    std::uint64_t seed_;
    std::uint64_t total_ = 0;
    unsigned char buf_[32];
    std::size_t buffered_ = 0;
};

}  // namespace

std::uint64_t xxh64(const void* data, std::size_t size, std::uint64_t seed) {
    Xxh64 h(seed);
    h.update(static_cast<const unsigned char*>(data), size);
    return h.digest();
}

std::uint64_t hash_file(const std::string& path, std::int64_t* bytes) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
    Xxh64 h;
    std::vector<unsigned char> buf(std::size_t{1} << 20);
    std::int64_t total = 0;
    for (;;) {
        ssize_t n = ::read(fd, buf.data(), buf.size());
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            int e = errno;
            ::close(fd);
            throw InputError(path, std::string("cannot read: ") + std::strerror(e));
        }
        if (n == 0) break;
        h.update(buf.data(), static_cast<std::size_t>(n));
        total += n;
    }
    ::close(fd);
    if (bytes) *bytes = total;
    return h.digest();
}

std::string hash_text(std::uint64_t h) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "xxh64:%016llx", static_cast<unsigned long long>(h));
    return buf;
}

// ---- the journal ------------------------------------------------------------------------

namespace {

class FileJournal final : public JournalSink {
public:
    FileJournal(std::string path, std::int64_t size, JournalSync sync)
        : path_(std::move(path)), size_(size), sync_(sync) {
        fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
        if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open the edit journal: " + std::strerror(errno));
        if (sync_ == JournalSync::Background) flusher_ = std::thread([this] { flush_loop(); });
    }
    ~FileJournal() override {
        if (flusher_.joinable()) {
            {
                std::lock_guard<std::mutex> lock(mutex_);
                stop_ = true;
            }
            wake_.notify_one();
            flusher_.join();
        }
        if (fd_ >= 0) ::close(fd_);
    }
    void append(std::string_view line) override {
        if (flush_errno_.load() != 0) {
            errno = flush_errno_.load();
            fail("an earlier flush of the edit journal failed");
        }
        buf_.assign(line);
        buf_ += '\n';
        std::size_t done = 0;
        while (done < buf_.size()) {
            ssize_t n = ::write(fd_, buf_.data() + done, buf_.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) fail("cannot write the edit journal");
            done += static_cast<std::size_t>(n);
        }
        if (sync_ == JournalSync::Data && ::fdatasync(fd_) != 0) fail("cannot flush the edit journal");
        size_ += static_cast<std::int64_t>(buf_.size());
        if (sync_ == JournalSync::Background) {
            {
                std::lock_guard<std::mutex> lock(mutex_);
                dirty_ = true;
            }
            wake_.notify_one();
        }
    }

private:
    void flush_loop() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            wake_.wait(lock, [this] { return dirty_ || stop_; });
            if (!dirty_ && stop_) return;
            dirty_ = false;
            lock.unlock();
            if (::fdatasync(fd_) != 0) flush_errno_.store(errno);
            lock.lock();
        }
    }
    [[noreturn]] void fail(const char* what) {
        int e = errno;
        // Take back a partial line so the next entry starts on a line of its own.
        if (::ftruncate(fd_, size_) != 0) {}
        throw std::runtime_error(path_ + ": " + what + ": " + std::strerror(e));
    }
    std::string path_;
    int fd_ = -1;
    std::int64_t size_;
    JournalSync sync_;
    std::string buf_;
    std::thread flusher_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool dirty_ = false, stop_ = false;
    std::atomic<int> flush_errno_{0};
};

std::string absolute_of(const std::string& p) { return fs::absolute(fs::path(p)).lexically_normal().string(); }

std::string folder_of(const std::string& edit_path) { return fs::path(absolute_of(edit_path)).parent_path().string(); }

/// The header line (without '\n'). "format" and "version" come first, so a
/// reader can tell what the file is from its first bytes.
std::string header_line(const std::string& edit_path, const EditSourceRef& src, const EditSession& s) {
    std::string rel = fs::path(src.path).lexically_proximate(folder_of(edit_path)).string();
    json rest = {{"writer", "rosemotion"},
                 {"source",
                  {{"path", rel},
                   {"absolute_path", src.path},
                   {"hash", hash_text(src.hash)},
                   {"bytes", src.bytes},
                   {"frames", src.frames}}},
                 {"history_budget_bytes", s.history().budget_bytes()},
                 {"base", state_to_json(s.base_state())}};
    return "{\"format\":\"rosemotion-edit\",\"version\":" + std::to_string(kEditFormatVersion) + "," +
           rest.dump().substr(1);
}

struct ParsedHeader {
    EditHeader header;
    json base;
    std::size_t end = 0;  ///< offset after the header's '\n'
};

std::uint64_t parse_hash(const std::string& file, const std::string& s) {
    // Every digit checked first: std::stoull alone would throw its own
    // exception on "xxh64:zz..." and read "xxh64:1zzz..." as 1.
    const bool hex = s.size() == 22 && s.rfind("xxh64:", 0) == 0 && std::all_of(s.begin() + 6, s.end(), [](char c) {
                         return std::isxdigit(static_cast<unsigned char>(c));
                     });
    if (!hex) throw InputError(file, "source hash \"" + s + "\" is not xxh64:<16 hex digits>", 1);
    return std::stoull(s.substr(6), nullptr, 16);
}

ParsedHeader parse_header(const std::string& file, const std::string& text) {
    std::size_t nl = text.find('\n');
    if (text.empty()) throw InputError(file, "empty file, not a rosemotion edit");
    const bool looks_like_edit =
        text.compare(0, 1, "{") == 0 &&
        text.substr(0, std::min<std::size_t>(nl, 200)).find("rosemotion-edit") != std::string::npos;
    if (!looks_like_edit)
        throw InputError(file, "not a rosemotion edit file (its first line is not an edit header)", 1);
    if (nl == std::string::npos) throw InputError(file, "incomplete header line (no end of line)", 1);
    check_json_nesting(std::string_view(text).substr(0, nl), file);  // docs/reliability.md 2
    json h;
    try {
        h = json::parse(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nl));
    } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e999 (a fuzz finding)
        throw InputError(file, std::string("header is not JSON: ") + e.what(), 1);
    }
    // find() and == do not throw, whatever "format" holds (value() threw
    // json::type_error on a non-string one: a fuzzer finding).
    if (!h.is_object() || h.find("format") == h.end() || *h.find("format") != "rosemotion-edit")
        throw InputError(file, "not a rosemotion edit file (the header lacks \"format\": \"rosemotion-edit\")", 1);
    ParsedHeader p;
    p.end = nl + 1;
    try {
        p.header.version = json_integer_at<int>(h.at("version"), "version");
        if (p.header.version > kEditFormatVersion)
            throw InputError(file,
                             "written by a newer version of rosemotion (edit format version " +
                                 std::to_string(p.header.version) + "; this build reads up to version " +
                                 std::to_string(kEditFormatVersion) + ")",
                             1);
        if (p.header.version < 1)
            throw InputError(file, "edit format version " + std::to_string(p.header.version) + " does not exist", 1);
        p.header.writer = h.value("writer", "");
        const json& s = h.at("source");
        p.header.stored_path = s.at("path").get<std::string>();
        p.header.stored_absolute_path = s.value("absolute_path", "");
        p.header.source.hash = parse_hash(file, s.at("hash").get<std::string>());
        p.header.source.bytes = json_integer_at<std::int64_t>(s.at("bytes"), "bytes");
        p.header.source.frames = json_integer_at<int>(s.at("frames"), "frames");
        p.header.history_budget_bytes =
            json_integer_at<std::size_t>(h.at("history_budget_bytes"), "history_budget_bytes");
        p.base = h.at("base");
    } catch (const json::exception& e) {
        throw InputError(file, std::string("malformed header: ") + e.what(), 1);
    }
    // The source: relative to the edit file's folder first, then the absolute path.
    fs::path rel(p.header.stored_path);
    std::string resolved =
        rel.is_absolute() ? rel.string() : (fs::path(folder_of(file)) / rel).lexically_normal().string();
    // exists() with an error code: a path the system cannot look up (a name
    // too long, ENAMETOOLONG: a fuzz finding) is a path that is not there.
    auto there = [](const std::string& path) {
        std::error_code ec;
        return fs::exists(path, ec);
    };
    if (!there(resolved) && !p.header.stored_absolute_path.empty() && there(p.header.stored_absolute_path))
        resolved = p.header.stored_absolute_path;
    p.header.source.path = resolved;
    for (std::size_t i = p.end; i < text.size(); ++i)
        if (text[i] == '\n') ++p.header.journal_lines;
    return p;
}

}  // namespace

// ---- EditFile -------------------------------------------------------------------------------

EditFile::~EditFile() = default;

void EditFile::attach_journal(std::int64_t valid_bytes) {
    session_->set_journal(std::make_unique<FileJournal>(path_, valid_bytes, options_.sync));
}

std::unique_ptr<EditFile> EditFile::create(const std::string& edit_path, const std::string& source_path,
                                           std::shared_ptr<const FrameTimeline> source, EditOpenOptions options) {
    std::unique_ptr<EditFile> f(new EditFile());
    f->path_ = edit_path;
    f->options_ = options;
    f->source_.path = absolute_of(source_path);
    f->source_.hash = hash_file(source_path, &f->source_.bytes);
    f->source_.frames = source->frame_count();
    f->session_ = std::make_unique<EditSession>(std::move(source), options.session);
    f->save();
    return f;
}

EditHeader EditFile::read_header(const std::string& edit_path) {
    return parse_edit_header(edit_path, read_file(edit_path));
}

std::unique_ptr<EditFile> EditFile::open(const std::string& edit_path, const EditSourceLoader& load,
                                         EditOpenOptions options) {
    EditHeader h = read_header(edit_path);
    std::error_code ec;
    if (!fs::exists(h.source.path, ec))
        throw InputError(edit_path,
                         "its source \"" + h.stored_path + "\" is missing (looked for " + h.source.path +
                             (h.stored_absolute_path.empty() ? "" : " and " + h.stored_absolute_path) + ")",
                         1);
    EditSourceRef actual = h.source;
    actual.hash = hash_file(h.source.path, &actual.bytes);
    std::vector<std::string> warnings;
    if (actual.hash != h.source.hash || actual.bytes != h.source.bytes) {
        std::string msg = "its source " + h.source.path + " has changed since the edit was made (" +
                          hash_text(actual.hash) + ", " + std::to_string(actual.bytes) + " bytes; the edit expects " +
                          hash_text(h.source.hash) + ", " + std::to_string(h.source.bytes) + " bytes)";
        if (!options.accept_changed_source)
            throw InputError(edit_path, msg + "; open it anyway with --accept-changed-source", 1);
        warnings.push_back(edit_path + ": warning: " + msg);
    }
    auto source = load(h.source.path);
    auto f = open_with_source(edit_path, std::move(source), actual, options);
    f->warnings_.insert(f->warnings_.begin(), warnings.begin(), warnings.end());
    return f;
}

EditHeader parse_edit_header(const std::string& file, const std::string& text) {
    return parse_header(file, text).header;
}

EditReplay replay_edit_text(const std::string& file, const std::string& text,
                            std::shared_ptr<const FrameTimeline> source, SessionOptions options) {
    ParsedHeader p = parse_header(file, text);
    if (source->frame_count() != p.header.source.frames)
        throw InputError(file,
                         "its source has " + std::to_string(source->frame_count()) + " frames, the edit was made on " +
                             std::to_string(p.header.source.frames),
                         1);
    EditReplay r;
    r.header = p.header;
    options.history_budget_bytes = p.header.history_budget_bytes;
    EditState base;
    try {
        base = state_from_json(p.base, source->frame_count());
    } catch (const EditError& e) {
        throw InputError(file, std::string("header: ") + e.what(), 1);
    }
    r.session = std::make_unique<EditSession>(std::move(source), std::move(base), options);
    EditSession& s = *r.session;

    // Replay the journal, line by line.
    std::size_t pos = p.end;
    std::int64_t line_no = 1;
    while (pos < text.size()) {
        ++line_no;
        std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) {
            r.warnings.push_back(file + ":" + std::to_string(line_no) + ": warning: ignored an incomplete last line (" +
                                 std::to_string(text.size() - pos) + " bytes; the program stopped while writing it)");
            break;
        }
        check_json_nesting(std::string_view(text).substr(pos, nl - pos), file, line_no - 1);
        try {
            json j = json::parse(text.begin() + static_cast<std::ptrdiff_t>(pos),
                                 text.begin() + static_cast<std::ptrdiff_t>(nl));
            std::string op = j.value("op", "");
            if (op == "undo")
                s.replay_undo(json_integer_at<int>(j.at("count"), "count"));
            else if (op == "redo")
                s.replay_redo(json_integer_at<int>(j.at("count"), "count"));
            else
                s.replay(command_from_json(j), j.value("merge", false));
        } catch (const json::exception& e) {
            throw InputError(file, std::string("journal entry is not valid: ") + e.what(), line_no);
        } catch (const EditError& e) {
            throw InputError(file, std::string("journal entry does not apply: ") + e.what(), line_no);
        }
        pos = nl + 1;
    }
    r.complete_bytes = pos;
    return r;
}

std::unique_ptr<EditFile> EditFile::open_with_source(const std::string& edit_path,
                                                     std::shared_ptr<const FrameTimeline> source,
                                                     const EditSourceRef& source_ref, EditOpenOptions options) {
    std::string text = read_file(edit_path);
    EditReplay r = replay_edit_text(edit_path, text, source, options.session);
    std::unique_ptr<EditFile> f(new EditFile());
    f->path_ = edit_path;
    f->options_ = options;
    f->source_ = source_ref;
    f->source_.frames = source->frame_count();
    f->session_ = std::move(r.session);
    f->warnings_ = std::move(r.warnings);
    const std::size_t pos = r.complete_bytes;
    if (pos < text.size()) {
        // Drop the torn line so the next entry starts on a line of its own.
        if (::truncate(edit_path.c_str(), static_cast<off_t>(pos)) != 0)
            throw std::runtime_error(edit_path + ": cannot drop the incomplete last line: " + std::strerror(errno));
    }
    f->session_->mark_saved();
    f->attach_journal(static_cast<std::int64_t>(pos));
    return f;
}

void EditFile::save() { save_as(path_); }

void EditFile::save_as(const std::string& edit_path) {
    EditSession& s = *session_;
    const History& h = s.history();
    std::string text = header_line(edit_path, source_, s);
    text += '\n';
    for (int i = 0; i < h.done_count(); ++i) (text += h.done(i).to_json().dump()) += '\n';
    for (int i = 0; i < h.undone_count(); ++i) (text += h.undone(i).to_json().dump()) += '\n';
    if (h.undone_count()) (text += json{{"op", "undo"}, {"count", h.undone_count()}}.dump()) += '\n';
    write_file_atomic(edit_path, text);
    path_ = edit_path;
    attach_journal(static_cast<std::int64_t>(text.size()));
    s.mark_saved();
}

}  // namespace rosemotion
