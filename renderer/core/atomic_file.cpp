#include "core/atomic_file.h"

#include "core/error.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <mutex>
#include <system_error>

namespace glanz {

namespace fs = std::filesystem;

namespace {

std::string reason(int err) {
    std::string s = std::strerror(err);
    if (!s.empty()) s[0] = char(std::tolower((unsigned char)s[0]));
    return s;
}

[[noreturn]] void fail(const fs::path& shown, const std::string& what) { throw InputError(shown.string() + ": " + what); }

std::optional<std::uint64_t> from_env(const char* name) {
    const char* v = std::getenv(name);
    if (!v || !*v) return std::nullopt;
    return std::strtoull(v, nullptr, 10);
}

// The temporary files that exist now, for the signal handler: fixed storage
// and atomic flags, since the handler may only call async-signal-safe code.
constexpr int temp_slots = 8;
struct TempSlot {
    std::atomic<bool> used{false};
    char path[PATH_MAX];
};
TempSlot temp_registry[temp_slots];
constexpr int cleanup_signals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction previous_action[std::size(cleanup_signals)];

extern "C" void remove_temporaries_and_reraise(int sig) {
    for (TempSlot& s : temp_registry)
        if (s.used.load()) ::unlink(s.path);
    for (std::size_t k = 0; k < std::size(cleanup_signals); ++k)
        if (cleanup_signals[k] == sig) ::sigaction(sig, &previous_action[k], nullptr);
    // Delivered when the handler returns, with the earlier action (the
    // default ends the process, so its status says which signal).
    ::raise(sig);
}

void install_handlers() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (std::size_t k = 0; k < std::size(cleanup_signals); ++k) {
            struct sigaction old {};
            ::sigaction(cleanup_signals[k], nullptr, &old);
            if (old.sa_handler == SIG_IGN) continue;  // e.g. SIGHUP under nohup stays ignored
            previous_action[k] = old;
            struct sigaction sa {};
            sa.sa_handler = remove_temporaries_and_reraise;
            sigemptyset(&sa.sa_mask);
            for (int s : cleanup_signals) sigaddset(&sa.sa_mask, s);
            ::sigaction(cleanup_signals[k], &sa, nullptr);
        }
    });
}

// Holds a temporary path in the registry while it may exist.
class RegisteredTemp {
public:
    RegisteredTemp(const fs::path& tmp, const fs::path& shown) {
        install_handlers();
        const std::string& s = tmp.native();
        if (s.size() >= PATH_MAX) fail(shown, "the path is too long");
        static std::mutex m;  // slots are claimed under a lock, released atomically
        const std::lock_guard lock(m);
        for (TempSlot& t : temp_registry)
            if (!t.used.load()) {
                std::memcpy(t.path, s.c_str(), s.size() + 1);
                t.used.store(true);
                slot_ = &t;
                return;
            }
        throw std::runtime_error(shown.string() + ": too many files are being written at once");
    }
    ~RegisteredTemp() { slot_->used.store(false); }
    RegisteredTemp(const RegisteredTemp&) = delete;
    RegisteredTemp& operator=(const RegisteredTemp&) = delete;

private:
    TempSlot* slot_ = nullptr;
};

// FNV-1a, 64 bits: only to make cut names distinct, not for security.
std::string hash_hex(const std::string& s) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)h);
    return buf;
}

constexpr std::size_t name_max = NAME_MAX;  // 255 on Linux
constexpr std::size_t pid_digits = 10;      // the longest PID (pid_t is 32 bits)

struct TempNaming {
    std::string prefix;  // ".STEM.tmp"; the PID and the suffix follow
    std::string suffix;  // the target's extension, when it fits
};

TempNaming naming_for(const fs::path& target) {
    const std::string stem = target.stem().string(), ext = target.extension().string();
    TempNaming n;
    n.suffix = ext.size() <= 32 ? ext : "";
    const std::size_t fixed = 1 + 4 + pid_digits + n.suffix.size();  // "." ".tmp" PID EXT
    // Built by appending: GCC 12 warns (wrongly) about "." + a temporary string.
    n.prefix.assign(1, '.');
    if (fixed + stem.size() <= name_max && n.suffix == ext) {
        n.prefix += stem;
    } else {
        std::string h = "~";
        h += hash_hex(target.filename().string());
        const std::size_t room = name_max - fixed - h.size();
        n.prefix += stem.substr(0, std::min(room, stem.size()));
        n.prefix += h;
    }
    n.prefix += ".tmp";
    return n;
}

// The directory a file is in.
fs::path directory_of(const fs::path& file) { return file.parent_path().empty() ? fs::path(".") : file.parent_path(); }

bool process_running(long pid) {
    if (pid <= 0 || pid > INT_MAX) return false;
    return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

const char* special_kind(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

void write_all(int fd, std::span<const unsigned char> bytes, const fs::path& shown) {
    constexpr std::uint64_t none = UINT64_MAX;
    std::uint64_t budget = write_fault_after_bytes().value_or(none);
    std::uint64_t pause = write_pause_after_bytes().value_or(none);
    std::size_t done = 0;
    while (done < bytes.size()) {
        if (done == pause) {
            for (int k = 0; k < 1000; ++k) ::usleep(10000);  // 10 s in steps, for a signal to arrive
            pause = none;
        }
        if (budget == 0) fail(shown, reason(ENOSPC));
        std::uint64_t n = bytes.size() - done;
        n = std::min({n, budget, pause > done ? pause - done : n});
        const ssize_t w = ::write(fd, bytes.data() + done, std::size_t(n));
        if (w < 0) {
            if (errno == EINTR) continue;
            fail(shown, reason(errno));
        }
        if (w == 0) fail(shown, reason(ENOSPC));  // write(2) makes no progress only when the device is full
        done += std::size_t(w);
        if (budget != none) budget -= std::uint64_t(w);
    }
}

}  // namespace

std::optional<std::uint64_t>& write_fault_after_bytes() {
    static std::optional<std::uint64_t> bytes = from_env("GLANZ_WRITE_FAULT_AFTER_BYTES");
    return bytes;
}

std::optional<std::uint64_t>& write_pause_after_bytes() {
    static std::optional<std::uint64_t> bytes = from_env("GLANZ_WRITE_PAUSE_AFTER_BYTES");
    return bytes;
}

fs::path resolve_output_target(const fs::path& path) {
    fs::path p = path;
    for (int hops = 0; hops < 40; ++hops) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0) {
            if (errno != ENOENT) fail(path, reason(errno));
            const fs::path dir = directory_of(p);
            std::error_code ec;
            if (!fs::is_directory(dir, ec)) fail(path, "directory " + dir.string() + " does not exist");
            return p;
        }
        if (S_ISREG(st.st_mode)) return p;
        if (!S_ISLNK(st.st_mode))
            fail(path, std::string("is ") + special_kind(st.st_mode) + "; glanz writes only regular files");
        std::error_code ec;
        const fs::path link = fs::read_symlink(p, ec);
        if (ec) fail(path, reason(ec.value()));
        p = link.is_absolute() ? link : p.parent_path() / link;
    }
    fail(path, reason(ELOOP));
}

bool same_file(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    if (fs::equivalent(a, b, ec)) return true;
    std::error_code ea, eb;
    const auto ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
    return !ea && !eb && ca == cb;
}

void check_writes(const std::vector<CommandFile>& writes, const std::vector<CommandFile>& reads) {
    for (std::size_t i = 0; i < writes.size(); ++i) {
        for (const CommandFile& r : reads)
            if (same_file(writes[i].path, r.path)) throw InputError(writes[i].option + ": is " + r.noun);
        for (std::size_t j = 0; j < i; ++j)
            if (same_file(writes[i].path, writes[j].path)) throw InputError(writes[i].option + ": is " + writes[j].noun);
    }
}

fs::path temporary_path_for(const fs::path& target) {
    const TempNaming n = naming_for(target);
    return target.parent_path() / (n.prefix + std::to_string(::getpid()) + n.suffix);
}

void remove_stale_temporaries(const fs::path& target) {
    const TempNaming n = naming_for(target);
    std::error_code ec;
    fs::directory_iterator it(directory_of(target), ec), end;
    const std::time_t day_ago = std::time(nullptr) - 24 * 3600;
    for (; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.size() <= n.prefix.size() + n.suffix.size() || name.compare(0, n.prefix.size(), n.prefix) != 0 ||
            name.compare(name.size() - n.suffix.size(), n.suffix.size(), n.suffix) != 0)
            continue;
        const std::string digits = name.substr(n.prefix.size(), name.size() - n.prefix.size() - n.suffix.size());
        if (digits.empty() || digits.size() > pid_digits ||
            !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
            continue;
        const long pid = std::strtol(digits.c_str(), nullptr, 10);
        if (pid == ::getpid()) continue;
        struct stat st {};
        if (::lstat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
        if (!process_running(pid) || st.st_mtime < day_ago) ::unlink(it->path().c_str());
    }
}

namespace {

// An open file, closed when it goes out of scope unless close() closed it.
class OpenFile {
public:
    explicit OpenFile(int fd) : fd_(fd) {}
    ~OpenFile() {
        if (fd_ >= 0) ::close(fd_);
    }
    OpenFile(const OpenFile&) = delete;
    OpenFile& operator=(const OpenFile&) = delete;
    int fd() const { return fd_; }
    // close(2): 0, or its errno.
    int close() {
        const int r = ::close(fd_);
        fd_ = -1;
        return r == 0 ? 0 : errno;
    }

private:
    int fd_;
};

// The bytes in the open file `fd`, each write(2) and the fsync checked. A
// replaced file's permissions are set after the bytes: a write by another
// user than root clears the set-user-ID and set-group-ID bits.
void write_and_sync(int fd, const fs::path& target, std::span<const unsigned char> bytes, const fs::path& shown) {
    write_all(fd, bytes, shown);
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0) (void)::fchmod(fd, st.st_mode & 07777);
    if (::fsync(fd) != 0 && errno != EINVAL) fail(shown, reason(errno));
}

// A new name reaches the disk with its directory (best effort: the file is
// in place whatever this says).
void sync_directory(const fs::path& target) {
    const int dfd = ::open(directory_of(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        (void)::fsync(dfd);
        ::close(dfd);
    }
}

// The finished temporary file `tmp` closed and renamed onto `target`, or
// removed.
void close_and_rename(OpenFile& file, const fs::path& tmp, const fs::path& target, const fs::path& shown) {
    if (const int err = file.close()) {
        ::unlink(tmp.c_str());
        fail(shown, reason(err));
    }
    if (::rename(tmp.c_str(), target.c_str()) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        fail(shown, "cannot rename the finished file into place: " + reason(err));
    }
    sync_directory(target);
}

// The temporary name of a replacement of `target`, free and registered for
// the signal handler while this lives: the leftovers of earlier writes
// removed, and a file of this process's name (an earlier process with this
// PID) unlinked.
struct TemporaryName {
    TemporaryName(const fs::path& target, const fs::path& shown)
        : path((remove_stale_temporaries(target), temporary_path_for(target))), registered(path, shown) {
        ::unlink(path.c_str());
    }
    const fs::path path;
    const RegisteredTemp registered;
};

// Whether linkat's error says that this system cannot give a file without
// a name a name (no /proc, a restriction on links), where the named way
// may still work, rather than that this link failed (a full disk, a quota).
bool cannot_link_here(int err) {
    return err == ENOENT || err == EPERM || err == EACCES || err == EXDEV || err == EOPNOTSUPP || err == ENOSYS ||
           err == EINVAL;
}

// The write as a file without a name (O_TMPFILE) until it is whole: a
// process that dies in it, even by SIGKILL, leaves nothing. The file is
// then linked to the target's name where there is none yet, else to the
// temporary name and renamed over it. Only a replacement looks for the
// leftovers of earlier writes (remove_stale_temporaries reads the whole
// directory): a new file's write has nothing to look for. False where the
// filesystem or the system cannot do this (the named way then writes the
// file, and reports a failure to create it in its own words).
bool write_unnamed(const fs::path& target, std::span<const unsigned char> bytes, const fs::path& shown) {
    if (named_temporary_files()) return false;
    OpenFile file(::open(directory_of(target).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666));
    if (file.fd() < 0) return false;
    write_and_sync(file.fd(), target, bytes, shown);
    char self[32];
    std::snprintf(self, sizeof self, "/proc/self/fd/%d", file.fd());
    if (::linkat(AT_FDCWD, self, AT_FDCWD, target.c_str(), AT_SYMLINK_FOLLOW) == 0) {
        struct stat mine {};
        (void)::fstat(file.fd(), &mine);
        if (const int err = file.close()) {
            // The name is this write's, unless another writer has renamed its file onto it since.
            struct stat now {};
            if (::lstat(target.c_str(), &now) == 0 && now.st_dev == mine.st_dev && now.st_ino == mine.st_ino)
                ::unlink(target.c_str());
            fail(shown, reason(err));
        }
        sync_directory(target);
        return true;
    }
    if (const int err = errno; err != EEXIST) {
        if (cannot_link_here(err)) return false;
        fail(shown, reason(err));
    }
    const TemporaryName tmp(target, shown);
    if (::linkat(AT_FDCWD, self, AT_FDCWD, tmp.path.c_str(), AT_SYMLINK_FOLLOW) != 0) {
        const int err = errno;
        if (cannot_link_here(err)) return false;
        fail(shown, reason(err));
    }
    close_and_rename(file, tmp.path, target, shown);
    return true;
}

}  // namespace

bool& named_temporary_files() {
    static bool named = from_env("GLANZ_NAMED_TEMPORARY_FILES").value_or(0) != 0;
    return named;
}

void write_file_atomically(const fs::path& path, std::span<const unsigned char> bytes) {
    const fs::path target = resolve_output_target(path);
    if (write_unnamed(target, bytes, path)) return;
    const TemporaryName tmp(target, path);
    OpenFile file(::open(tmp.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666));
    if (file.fd() < 0) fail(path, "cannot create a file in " + directory_of(tmp.path).string() + ": " + reason(errno));
    try {
        write_and_sync(file.fd(), target, bytes, path);
    } catch (...) {
        ::unlink(tmp.path.c_str());
        throw;
    }
    close_and_rename(file, tmp.path, target, path);
}

void write_standard_output(std::span<const unsigned char> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t w = ::write(STDOUT_FILENO, bytes.data() + done, bytes.size() - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) fail("standard output", reason(w < 0 ? errno : ENOSPC));
        done += std::size_t(w);
    }
}

}  // namespace glanz
