// File helpers: whole-file reads and atomic writes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace rosemotion {

/// Asks for transparent huge pages on a large buffer before its first touch
/// (no-op below 8 MB or where unsupported): faulting in 4 KiB pages one by
/// one dominated BVH read and write times on virtual machines (~10 us each).
void advise_huge_pages(const void* p, std::size_t bytes);

/// Reads a whole file into a string. Throws InputError naming the file.
std::string read_file(const std::string& path);

/// Reads at most the first `n` bytes of a file (to judge its content before
/// reading it whole); `file_size`, when given, receives its size in bytes.
/// Throws InputError like read_file (cannot open, a directory, read error).
std::string read_head(const std::string& path, std::size_t n, std::int64_t* file_size = nullptr);

/// Writes `data` to `path` atomically. The content goes to a file without a
/// name (O_TMPFILE on Linux), is flushed (fsync) and only then linked into
/// place (replacing an existing file by rename), so a process killed at any
/// moment leaves either the old file or the complete new one. Where the file
/// system has no O_TMPFILE, a temporary ".NAME.tmp-PID-XXXXXX" beside the
/// target is used instead; temporaries left by a killed process (its PID no
/// longer runs) are removed by the next write into the same folder. On any
/// failure (full disk, EFBIG, read-only folder) nothing new is left, the
/// destination is untouched and std::runtime_error names the path and the
/// system's reason.
void write_file_atomic(const std::string& path, std::string_view data);

/// Same, with a producer that appends the content to a string buffer.
void write_file_atomic(const std::string& path, const std::function<void(std::string&)>& produce);

/// Same, streamed: `produce` appends to the buffer it is given and may call
/// `flush` at any time, which writes what the buffer holds and empties it,
/// so the content is never held whole. Atomic like the above: nothing is at
/// `path` until produce has returned and the content is flushed; an
/// exception from produce leaves the destination untouched.
void write_file_atomic_streamed(
    const std::string& path,
    const std::function<void(std::string& buffer, const std::function<void()>& flush)>& produce);

/// One file of a set written together.
struct FileContent {
    std::string path;
    std::string_view data;
};

/// Writes several files all or nothing: every content is written and flushed
/// unnamed first, then each replaces its target; if a step fails, the targets
/// already replaced get their old content back (hard-link backups), targets
/// that did not exist are removed, and std::runtime_error names the file.
/// A kill -9 during the final renames (microseconds) can leave a mixed set,
/// never a partial file.
void write_files_atomic(const std::vector<FileContent>& files);

/// Removes the temporaries and backups a killed write left in `dir`
/// (".NAME.tmp-PID-*" and ".NAME.bak-PID-*" whose process no longer runs).
/// Called by the writers above once per folder and process; returns how many
/// were removed.
int remove_stale_temporaries(const std::string& dir);

/// Creates a folder and its missing parents, remembering which it created;
/// unless keep() is called, the destructor removes those again (when empty),
/// so an output that fails leaves no empty folder behind.
class CreatedDirectories {
public:
    /// Creates `dir` (and parents) where missing; throws std::runtime_error
    /// naming the folder when it cannot.
    explicit CreatedDirectories(const std::string& dir);
    ~CreatedDirectories();
    CreatedDirectories(const CreatedDirectories&) = delete;
    CreatedDirectories& operator=(const CreatedDirectories&) = delete;
    /// The output is complete: leave the folders.
    void keep() { created_.clear(); }

private:
    std::vector<std::string> created_;  // outermost first
};

/// Files an output creates one by one (a frame series): remembers each
/// path; unless keep() is called, the destructor removes them.
class CreatedFiles {
public:
    CreatedFiles() = default;
    ~CreatedFiles();
    CreatedFiles(const CreatedFiles&) = delete;
    CreatedFiles& operator=(const CreatedFiles&) = delete;
    /// Call for a `path` this output writes (before or after the write) that
    /// did not exist before; a path never written is skipped on removal.
    void add(std::string path) { paths_.push_back(std::move(path)); }
    void keep() { paths_.clear(); }

private:
    std::vector<std::string> paths_;
};

}  // namespace rosemotion
