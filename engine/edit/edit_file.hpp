// The edit file (.rmedit, docs/edit-format.md): JSON lines. The first line is
// the header (format, version, the source by path and content hash, the
// history budget, the base state); every following line is one journal entry
// (a command, an undo or a redo), appended and flushed as each returns, so a
// killed process loses nothing that returned. Opening replays the journal;
// saving compacts it (temporary file + rename).
#pragma once

#include "edit/session.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rosemotion {

/// Newest edit format version this build reads and the one it writes.
constexpr int kEditFormatVersion = 1;

/// XXH64 (xxHash's 64-bit hash, seed 0) of a byte string.
std::uint64_t xxh64(const void* data, std::size_t size, std::uint64_t seed = 0);
/// XXH64 of a file's bytes, read in 1 MiB blocks. Throws InputError naming
/// the file when it cannot be read. `bytes` receives the file's size.
std::uint64_t hash_file(const std::string& path, std::int64_t* bytes = nullptr);
/// "xxh64:" and 16 lower-case hex digits.
std::string hash_text(std::uint64_t h);

/// The source an edit refers to.
struct EditSourceRef {
    std::string path;        ///< absolute path of the source file (resolved)
    std::uint64_t hash = 0;  ///< XXH64 of its bytes
    std::int64_t bytes = 0;  ///< its size
    int frames = 0;          ///< source frames it holds
};

/// What the header line says.
struct EditHeader {
    int version = 0;
    std::string writer;
    std::string stored_path;           ///< "path" as written (relative to the edit file when possible)
    std::string stored_absolute_path;  ///< "absolute_path" as written
    EditSourceRef source;              ///< path resolved against the edit file's folder
    std::size_t history_budget_bytes = 0;
    int journal_lines = 0;  ///< complete entries after the header
};

/// How durable each journal append is.
enum class JournalSync {
    /// write() before the call returns (survives a kill -9: the kernel has the
    /// line), fdatasync() on a flusher thread right after (a power loss loses at
    /// most the steps of the last few milliseconds). The default: a flush costs
    /// 2-10 ms on the disks measured, more than an editor's step may take.
    Background,
    Data,  ///< write() then fdatasync() before the call returns: also survives a power loss
    None,  ///< write() only: survives the process being killed, not the machine stopping
};

struct EditOpenOptions {
    /// A source whose hash differs is an error (InputError) unless this is set;
    /// then it is a warning and the edit opens if its frames still fit.
    bool accept_changed_source = false;
    JournalSync sync = JournalSync::Background;
    SessionOptions session;
};

/// Loads the source take's frame timeline from its (resolved) path.
using EditSourceLoader = std::function<std::shared_ptr<const FrameTimeline>(const std::string& path)>;

/// Reads the header line of an edit file's text. `file` names it in messages
/// and is the place the source path is resolved from (its folder). Throws
/// InputError naming the file, line 1.
EditHeader parse_edit_header(const std::string& file, const std::string& text);

/// An edit file's text read over its source: the header checked, the journal
/// replayed into a session.
struct EditReplay {
    EditHeader header;
    std::unique_ptr<EditSession> session;
    std::size_t complete_bytes = 0;     ///< where the last complete line ends
    std::vector<std::string> warnings;  ///< an incomplete last line (ignored)
};
/// What EditFile::open_with_source does with the file's bytes, without
/// touching the file (the fuzzers run it on arbitrary bytes): the source must
/// have the header's frame count. Throws InputError naming `file` and the line.
EditReplay replay_edit_text(const std::string& file, const std::string& text,
                            std::shared_ptr<const FrameTimeline> source, SessionOptions options = {});

/// An edit session bound to its .rmedit file.
class EditFile {
public:
    /// Starts a new edit of `source_path` (whose frames `source` describes) in
    /// `edit_path`, replacing any file there. Hashes the source.
    static std::unique_ptr<EditFile> create(const std::string& edit_path, const std::string& source_path,
                                            std::shared_ptr<const FrameTimeline> source, EditOpenOptions options = {});
    /// Opens an edit: checks the header (a newer version is refused: "written
    /// by a newer version"), hashes and loads the source, replays the journal.
    /// An incomplete last line (a write cut short) is dropped from the file
    /// with a warning. Throws InputError naming the file and line.
    static std::unique_ptr<EditFile> open(const std::string& edit_path, const EditSourceLoader& load,
                                          EditOpenOptions options = {});
    /// Reads and checks the header only (no source, no replay).
    static EditHeader read_header(const std::string& edit_path);
    /// The same without hashing: what open() does before it replays.
    static std::unique_ptr<EditFile> open_with_source(const std::string& edit_path,
                                                      std::shared_ptr<const FrameTimeline> source,
                                                      const EditSourceRef& source_ref, EditOpenOptions options = {});

    /// Compacts the journal into the file: header with the base state, then
    /// one line per kept history step (and the undone ones followed by an
    /// undo), written to a temporary file and renamed into place.
    void save();
    /// Saves to another path and continues the journal there.
    void save_as(const std::string& edit_path);

    EditSession& session() { return *session_; }
    const EditSession& session() const { return *session_; }
    const std::string& path() const { return path_; }
    const EditSourceRef& source() const { return source_; }
    /// Warnings from opening (torn last line, changed source).
    const std::vector<std::string>& warnings() const { return warnings_; }
    ~EditFile();

private:
    EditFile() = default;
    void attach_journal(std::int64_t valid_bytes);

    std::string path_;
    EditSourceRef source_;
    EditOpenOptions options_;
    std::unique_ptr<EditSession> session_;
    std::vector<std::string> warnings_;
};

}  // namespace rosemotion
