#include "util/io_util.hpp"

#include "util/error.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>

namespace rosemotion {

void advise_huge_pages(const void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
    if (bytes < 4 * huge) return;
    std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
    std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
    if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

namespace {

// Opens a file to read (the caller closes it); `st` gets its status. Throws
// InputError naming the file when it cannot be opened or is a folder.
int open_to_read(const std::string& path, struct stat& st) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
    st = {};
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        ::close(fd);
        throw InputError(path, "is a directory, not a file");
    }
    return fd;
}

}  // namespace

std::string read_file(const std::string& path) {
    struct stat st {};
    const int fd = open_to_read(path, st);
    std::string data;
    if (st.st_size > 0) data.reserve(static_cast<std::size_t>(st.st_size));
    char buf[1 << 16];
    for (;;) {
        ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EINTR) continue;
            int e = errno;
            ::close(fd);
            throw InputError(path, std::string("read failed: ") + std::strerror(e));
        }
        if (n == 0) break;
        data.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
    return data;
}

namespace {

std::string errno_text(int e) { return std::strerror(e); }

std::string dir_of(const std::string& path) {
    std::string d = std::filesystem::path(path).parent_path().string();
    return d.empty() ? "." : d;
}

std::string name_of(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// ".NAME.tmp-PID-XXXXXX" / ".NAME.bak-PID-N": the PID of the writer, or -1
// when `entry` is not such a name.
long writer_pid(const std::string& entry) {
    if (entry.size() < 2 || entry[0] != '.') return -1;
    for (const char* tag : {".tmp-", ".bak-"}) {
        std::size_t at = entry.rfind(tag);
        if (at == std::string::npos || at == 0) continue;
        std::size_t b = at + 5, e = b;
        while (e < entry.size() && entry[e] >= '0' && entry[e] <= '9') ++e;
        if (e == b || e >= entry.size() || entry[e] != '-' || e - b > 9) continue;
        return std::stol(entry.substr(b, e - b));
    }
    return -1;
}

// Once per folder and process: the scan costs one directory listing, so a
// series of thousands of files into one folder stays linear.
void remove_stale_once(const std::string& dir) {
    static std::mutex mutex;
    static std::set<std::string> done;
    std::error_code ec;
    std::string key = std::filesystem::weakly_canonical(dir, ec).string();
    if (ec) key = dir;
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (!done.insert(key).second) return;
    }
    remove_stale_temporaries(dir);
}

std::atomic<unsigned> temp_counter{0};

// A named temporary beside `target`: ".NAME.tmp-PID-XXXXXX", created (0600).
int make_named_temp(const std::string& target, std::string& temp_path) {
    std::string tmpl = (std::filesystem::path(dir_of(target)) /
                        ("." + name_of(target) + ".tmp-" + std::to_string(::getpid()) + "-XXXXXX"))
                           .string();
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    int fd = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd >= 0) temp_path = name.data();
    return fd;
}

// The content of one output while it is written: unnamed (O_TMPFILE) where
// the file system allows, else a named temporary.
class PendingFile {
public:
    explicit PendingFile(std::string target) : target_(std::move(target)) {
        const std::string dir = dir_of(target_);
        remove_stale_once(dir);
#ifdef O_TMPFILE
        // Naming an unnamed file goes through /proc/self/fd (linkat with
        // AT_EMPTY_PATH needs a capability); without /proc, use a name.
        static const bool have_proc = ::access("/proc/self/fd", X_OK) == 0;
        fd_ = have_proc ? ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644) : -1;
        if (fd_ >= 0) return;
        if (!have_proc) errno = EOPNOTSUPP;
        const int e = errno;
        // No O_TMPFILE here (old kernel, a file system without it): fall back.
        if (e != EOPNOTSUPP && e != EISDIR && e != EINVAL && e != ENOSYS)
            throw std::runtime_error(target_ + ": cannot create the output in " + dir + ": " + errno_text(e));
#endif
        fd_ = make_named_temp(target_, temp_);
        if (fd_ < 0)
            throw std::runtime_error(target_ + ": cannot create a temporary file in " + dir + ": " + errno_text(errno));
    }
    ~PendingFile() {
        if (fd_ >= 0) ::close(fd_);
        if (!temp_.empty()) ::unlink(temp_.c_str());
    }
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;

    const std::string& target() const { return target_; }

    /// Writes all of `data`, then makes it durable; throws naming the target.
    void write_all(std::string_view data) {
        write_some(data);
        make_durable();
    }

    /// Appends `data` to the content; throws naming the target.
    void write_some(std::string_view data) {
        const char* p = data.data();
        std::size_t left = data.size();
        while (left > 0) {
            ssize_t n = ::write(fd_, p, left);
            if (n < 0) {
                if (errno == EINTR) continue;
                fail("write failed");
            }
            p += n;
            left -= static_cast<std::size_t>(n);
        }
    }

    /// The content is complete: permissions and fsync; throws.
    void make_durable() {
        if (::fchmod(fd_, 0644) != 0) fail("chmod failed");
        if (::fsync(fd_) != 0) fail("fsync failed");
    }

    /// Gives the unnamed content a temporary name beside the target (no-op
    /// for a named temporary); returns it.
    const std::string& name_it() {
        if (!temp_.empty()) return temp_;
        const std::string proc = "/proc/self/fd/" + std::to_string(fd_);
        for (int attempt = 0; attempt < 100; ++attempt) {
            std::string t =
                (std::filesystem::path(dir_of(target_)) /
                 ("." + name_of(target_) + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temp_counter++)))
                    .string();
            if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, t.c_str(), AT_SYMLINK_FOLLOW) == 0) {
                temp_ = t;
                return temp_;
            }
            if (errno != EEXIST) fail("cannot link the new file into its folder");
        }
        errno = EEXIST;
        fail("cannot link the new file into its folder");
    }

    /// Puts the content at the target, replacing what is there; throws.
    void commit() {
#ifdef O_TMPFILE
        if (temp_.empty()) {
            // A new target: link the unnamed file straight to its name (no
            // moment where a temporary name exists).
            const std::string proc = "/proc/self/fd/" + std::to_string(fd_);
            if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, target_.c_str(), AT_SYMLINK_FOLLOW) == 0) {
                close_fd();
                return;
            }
            if (errno != EEXIST) fail("cannot link the new file into place");
        }
#endif
        rename_into_place();
    }

    /// rename(temporary, target) after name_it(); throws naming the target.
    void rename_into_place() {
        name_it();
        close_fd();
        if (::rename(temp_.c_str(), target_.c_str()) != 0) fail("cannot rename the temporary file into place");
        temp_.clear();
    }

    /// The target now holds this content (done by the caller's rename).
    void release() { temp_.clear(); }

private:
    void close_fd() {
        if (fd_ >= 0 && ::close(fd_) != 0) {
            fd_ = -1;
            fail("close failed");
        }
        fd_ = -1;
    }
    [[noreturn]] void fail(const char* what) {
        const int e = errno;
        throw std::runtime_error(target_ + ": " + what + ": " + errno_text(e));
    }

    std::string target_;
    std::string temp_;  // the named temporary, when there is one
    int fd_ = -1;
};

void sync_dir(const std::string& dir) {
    int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

}  // namespace

int remove_stale_temporaries(const std::string& dir) {
    DIR* d = ::opendir(dir.c_str());
    if (!d) return 0;
    int removed = 0;
    while (dirent* e = ::readdir(d)) {
        std::string entry = e->d_name;
        long pid = writer_pid(entry);
        if (pid <= 0 || pid == ::getpid()) continue;
        if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running (or not ours to ask)
        if (::unlinkat(::dirfd(d), entry.c_str(), 0) == 0) ++removed;
    }
    ::closedir(d);
    return removed;
}

std::string read_head(const std::string& path, std::size_t n, std::int64_t* file_size) {
    struct stat st {};
    const int fd = open_to_read(path, st);
    if (file_size) *file_size = static_cast<std::int64_t>(st.st_size);
    std::string head(n, '\0');
    std::size_t got = 0;
    while (got < n) {
        ssize_t r = ::read(fd, head.data() + got, n - got);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            int e = errno;
            ::close(fd);
            throw InputError(path, std::string("read failed: ") + std::strerror(e));
        }
        if (r == 0) break;
        got += static_cast<std::size_t>(r);
    }
    ::close(fd);
    head.resize(got);
    return head;
}

void write_file_atomic(const std::string& path, std::string_view data) {
    PendingFile f(path);
    f.write_all(data);
    f.commit();
}

void write_file_atomic(const std::string& path, const std::function<void(std::string&)>& produce) {
    std::string buf;
    produce(buf);
    write_file_atomic(path, std::string_view(buf));
}

void write_file_atomic_streamed(const std::string& path,
                                const std::function<void(std::string&, const std::function<void()>&)>& produce) {
    PendingFile f(path);
    std::string buf;
    const std::function<void()> flush = [&] {
        f.write_some(buf);
        buf.clear();
    };
    produce(buf, flush);
    f.write_some(buf);
    f.make_durable();
    f.commit();
}

void write_files_atomic(const std::vector<FileContent>& files) {
    // 1. Every content written and flushed, unnamed.
    std::vector<std::unique_ptr<PendingFile>> pending;
    for (const auto& f : files) {
        pending.push_back(std::make_unique<PendingFile>(f.path));
        pending.back()->write_all(f.data);
    }
    // 2. Named beside their targets (still nothing replaced).
    for (auto& p : pending) p->name_it();
    // 3. Hard-link backups of the targets that exist, so a failed rename can
    // be undone. (A file system without hard links gets no backup.)
    struct Undo {
        std::string target, backup;
        bool existed = false;
    };
    std::vector<Undo> undo(pending.size());
    for (std::size_t i = 0; i < pending.size(); ++i) {
        Undo& u = undo[i];
        u.target = pending[i]->target();
        struct stat st {};
        if (::lstat(u.target.c_str(), &st) != 0) continue;
        u.existed = true;
        if (!S_ISREG(st.st_mode)) continue;
        for (int attempt = 0; attempt < 100; ++attempt) {
            std::string b = (std::filesystem::path(dir_of(u.target)) /
                             ("." + name_of(u.target) + ".bak-" + std::to_string(::getpid()) + "-" +
                              std::to_string(temp_counter++)))
                                .string();
            if (::link(u.target.c_str(), b.c_str()) == 0) {
                u.backup = b;
                break;
            }
            if (errno != EEXIST) break;
        }
    }
    auto drop_backups = [&] {
        for (auto& u : undo)
            if (!u.backup.empty()) ::unlink(u.backup.c_str());
    };
    // 4. Rename them all into place; undo on the first failure.
    for (std::size_t i = 0; i < pending.size(); ++i) {
        try {
            pending[i]->rename_into_place();
        } catch (const std::runtime_error& e) {
            for (std::size_t k = 0; k < i; ++k) {
                Undo& u = undo[k];
                if (!u.backup.empty() && ::rename(u.backup.c_str(), u.target.c_str()) == 0)
                    u.backup.clear();
                else if (!u.existed)
                    ::unlink(u.target.c_str());
            }
            drop_backups();
            throw std::runtime_error(std::string(e.what()) + " (no file in " + dir_of(pending[i]->target()) +
                                     " was changed)");
        }
    }
    drop_backups();
    std::set<std::string> dirs;
    for (const auto& f : files) dirs.insert(dir_of(f.path));
    for (const auto& d : dirs) sync_dir(d);
}

CreatedDirectories::CreatedDirectories(const std::string& dir) {
    namespace fs = std::filesystem;
    std::vector<fs::path> missing;
    std::error_code ec;
    for (fs::path p = fs::path(dir).lexically_normal(); !p.empty(); p = p.parent_path()) {
        if (fs::exists(p, ec) || p == p.parent_path()) break;
        missing.push_back(p);
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
        if (::mkdir(it->c_str(), 0777) == 0) {
            created_.push_back(it->string());
        } else if (errno != EEXIST) {
            const int e = errno;
            for (auto c = created_.rbegin(); c != created_.rend(); ++c) ::rmdir(c->c_str());
            created_.clear();
            throw std::runtime_error(it->string() + ": cannot create the folder: " + errno_text(e));
        }
    }
}

CreatedDirectories::~CreatedDirectories() {
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) ::rmdir(it->c_str());
}

CreatedFiles::~CreatedFiles() {
    for (auto it = paths_.rbegin(); it != paths_.rend(); ++it) ::unlink(it->c_str());
}

}  // namespace rosemotion
