#include "scene/isolated_import.h"

#include "core/error.h"
#include "scene/file_place.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <type_traits>
#include <vector>

extern char** environ;

namespace glanz {

namespace {

// The reply: magic, kind, then either a message or the meshes, then the end
// marker, all in the host's byte order (helper and caller are built together).
constexpr std::uint32_t reply_magic = 0x315a4c47;  // "GLZ1"
constexpr std::uint32_t end_magic = 0x2e444e45;    // "END."
enum class Kind : std::uint32_t { meshes = 1, input_error = 2, internal_error = 3 };

// ---- helper: blocking writes ---------------------------------------------------

struct Writer {
    int fd;
    void bytes(const void* data, std::size_t n) {
        const char* p = static_cast<const char*>(data);
        while (n > 0) {
            const ssize_t w = ::write(fd, p, n);
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) ::_exit(3);  // the parent has given up on us
            p += w;
            n -= std::size_t(w);
        }
    }
    void u32(std::uint32_t v) { bytes(&v, sizeof v); }
    void u64(std::uint64_t v) { bytes(&v, sizeof v); }
    void str(const std::string& s) {
        u64(s.size());
        bytes(s.data(), s.size());
    }
    // Straight from the vector's storage: the helper makes no copy either.
    template <class T>
    void vec(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        u64(v.size());
        bytes(v.data(), v.size() * sizeof(T));
    }
};

void write_material(Writer& w, const Material& m) {
    w.str(m.name);
    for (const Color& c : {m.ambient, m.diffuse, m.specular, m.emission}) w.bytes(&c, sizeof c);
    w.bytes(&m.shininess, sizeof m.shininess);
    w.u32(std::uint32_t(m.highlight));
    w.str(m.diffuse_texture);
    w.vec(m.diffuse_texture_bytes ? *m.diffuse_texture_bytes : std::vector<unsigned char>());
}

// The importer fills only positions, normals, texture coordinates and triangles of a Mesh (the
// scene sets the rest), so only those travel.
void write_file(Writer& w, const ImportedFile& f) {
    w.u64(f.skipped_nonfinite);
    w.u64(f.skipped_non_triangles);
    w.u64(f.materials.size());
    for (std::size_t i = 0; i < f.materials.size(); ++i) {
        write_material(w, f.materials[i]);
        w.str(i < f.textures.size() ? f.textures[i] : std::string());
    }
    w.vec(std::vector<char>(f.gltf.begin(), f.gltf.end()));
    w.u64(f.meshes.size());
    for (const ImportedMesh& im : f.meshes) {
        w.u64(std::uint64_t(std::int64_t(im.material_slot)));
        w.vec(im.mesh.positions);
        w.vec(im.mesh.normals);
        w.vec(im.mesh.uvs);
        w.vec(im.mesh.triangles);
    }
}

// ---- parent: reads with a deadline -----------------------------------------------

using Clock = std::chrono::steady_clock;

struct TimedOut {};
struct BadReply {
    std::string what;
};

struct Reader {
    int fd;
    Clock::time_point deadline;

    // Exactly n bytes, or BadReply on end of file, TimedOut at the deadline.
    void bytes(void* data, std::size_t n) {
        char* p = static_cast<char*>(data);
        while (n > 0) {
            // Rounded up: a deadline less than 1 ms away is still waited for,
            // so the helper is never stopped before its time.
            const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
            if (left <= 0) throw TimedOut{};
            pollfd pfd{fd, POLLIN, 0};
            const int r = ::poll(&pfd, 1, int(std::min<long long>(left, 1000 * 1000)));
            if (r < 0 && errno != EINTR) throw BadReply{std::string("poll: ") + std::strerror(errno)};
            if (r <= 0) continue;  // interrupted, or the poll timed out: check the deadline
            const ssize_t got = ::read(fd, p, n);
            if (got < 0 && errno == EINTR) continue;
            if (got < 0) throw BadReply{std::string("read: ") + std::strerror(errno)};
            if (got == 0) throw BadReply{"it ended early"};
            p += got;
            n -= std::size_t(got);
        }
    }
    std::uint32_t u32() {
        std::uint32_t v;
        bytes(&v, sizeof v);
        return v;
    }
    std::uint64_t u64() {
        std::uint64_t v;
        bytes(&v, sizeof v);
        return v;
    }
    // The storage grows only as fast as bytes arrive, so a garbage count
    // from a damaged helper cannot make the parent allocate what was never
    // sent; counts up to 1 GiB are reserved at once (virtual memory only
    // until written), so an ordinary mesh is read without reallocation.
    template <class T>
    void vec(std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const std::uint64_t n = u64();
        constexpr std::uint64_t reserve_limit = (std::uint64_t(1) << 30) / sizeof(T);
        constexpr std::size_t chunk = (std::size_t(1) << 22) / sizeof(T);
        v.clear();
        v.reserve(std::size_t(std::min(n, reserve_limit)));
        while (v.size() < n) {
            const std::size_t old = v.size(), k = std::size_t(std::min<std::uint64_t>(n - old, chunk));
            v.resize(old + k);
            bytes(v.data() + old, k * sizeof(T));
        }
    }
    std::string str() {
        std::string s;
        const std::uint64_t n = u64();
        if (n > (std::uint64_t(1) << 20)) throw BadReply{"a message of " + std::to_string(n) + " bytes"};
        s.resize(std::size_t(n));
        bytes(s.data(), s.size());
        return s;
    }
};

Material read_material(Reader& r) {
    Material m;
    m.name = r.str();
    for (Color* c : {&m.ambient, &m.diffuse, &m.specular, &m.emission}) r.bytes(c, sizeof *c);
    r.bytes(&m.shininess, sizeof m.shininess);
    const std::uint32_t h = r.u32();
    if (h > std::uint32_t(Highlight::blinn)) throw BadReply{"an unknown highlight"};
    m.highlight = Highlight(h);
    m.diffuse_texture = r.str();
    std::vector<unsigned char> bytes;
    r.vec(bytes);
    if (!bytes.empty()) m.diffuse_texture_bytes = std::make_shared<const std::vector<unsigned char>>(std::move(bytes));
    return m;
}

ImportedFile read_file(Reader& r) {
    ImportedFile f;
    f.skipped_nonfinite = r.u64();
    f.skipped_non_triangles = r.u64();
    // Counts are read one element at a time, so a garbage count ends in
    // "ended early" without allocating for it.
    for (std::uint64_t n = r.u64(); n > 0; --n) {
        f.materials.push_back(read_material(r));
        f.textures.push_back(r.str());
    }
    std::vector<char> gltf;
    r.vec(gltf);  // grows as bytes arrive, like the meshes
    f.gltf.assign(gltf.begin(), gltf.end());
    for (std::uint64_t n = r.u64(); n > 0; --n) {
        ImportedMesh im;
        const auto slot = std::int64_t(r.u64());
        if (slot < -1 || slot >= std::int64_t(f.materials.size())) throw BadReply{"a material slot out of range"};
        im.material_slot = int(slot);
        r.vec(im.mesh.positions);
        r.vec(im.mesh.normals);
        r.vec(im.mesh.uvs);
        r.vec(im.mesh.triangles);
        f.meshes.push_back(std::move(im));
    }
    return f;
}

// The helper's exit status, waiting through EINTR.
int reap(pid_t pid) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return status;
}

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

void serve_import(const std::function<ImportedFile()>& import, int fd) {
    Writer w{fd};
    w.u32(reply_magic);
    try {
        const ImportedFile f = import();
        w.u32(std::uint32_t(Kind::meshes));
        write_file(w, f);
    } catch (const InputError& e) {
        w.u32(std::uint32_t(Kind::input_error));
        w.str(e.what());
    } catch (const std::exception& e) {
        w.u32(std::uint32_t(Kind::internal_error));
        w.str(e.what());
    } catch (...) {
        w.u32(std::uint32_t(Kind::internal_error));
        w.str("unknown exception in the mesh importer");
    }
    w.u32(end_magic);
    // _exit, not exit: the reply is complete, and nothing else of the
    // helper's (atexit handlers, a leak check) may delay or change its end.
    ::_exit(0);
}

std::string import_helper_path() {
    static const std::string path = [] {
        auto usable = [](const std::filesystem::path& p) { return ::access(p.c_str(), X_OK) == 0; };
        if (const char* named = std::getenv("GLANZ_IMPORT_HELPER"))
            return std::string(*named && usable(named) ? named : "");
        std::error_code ec;
        const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
        if (!ec && usable(self.parent_path() / "glanz-import")) return (self.parent_path() / "glanz-import").string();
#ifdef GLANZ_IMPORT_HELPER  // set by renderer/CMakeLists.txt; not in builds without the helper (fuzzing)
        if (usable(GLANZ_IMPORT_HELPER)) return std::string(GLANZ_IMPORT_HELPER);
#endif
        return std::string();
    }();
    return path;
}

std::optional<ImportedFile> run_isolated(const std::vector<std::string>& command, const std::string& where,
                                         const std::string& file, double timeout_seconds) {
    const std::string prefix = file_place(where, "", file) + ": the mesh importer ";
    int fds[2];
    // O_CLOEXEC: no program started meanwhile, the helper included, may
    // hold the write end open, or the parent would never see end of file.
    if (command.empty() || ::pipe2(fds, O_CLOEXEC) != 0) return std::nullopt;
    Fd in{fds[0]}, out{fds[1]};
    // A new program, not a forked copy of this one: a fork of a process with
    // other threads (the render's) inherits whatever locks they held, and
    // the copy can wait on them forever (the allocator's, under
    // AddressSanitizer). posix_spawn starts the helper without running any
    // of this program's code in the child.
    posix_spawn_file_actions_t actions;
    if (::posix_spawn_file_actions_init(&actions) != 0) return std::nullopt;
    ::posix_spawn_file_actions_adddup2(&actions, out.fd, STDOUT_FILENO);
    ::posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    std::vector<char*> argv;
    for (const std::string& a : command) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int spawned = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    ::posix_spawn_file_actions_destroy(&actions);
    // Out of processes or memory: the caller imports in-process, without
    // the safety net, rather than refuse a good file.
    if (spawned != 0) return std::nullopt;
    ::close(out.fd);
    out.fd = -1;

    const auto timeout = std::chrono::duration<double>(std::max(timeout_seconds, 0.0));
    Reader r{in.fd, Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout)};
    bool killed = false;
    std::string bad;
    Kind kind{};
    std::string message;
    ImportedFile result;
    try {
        if (r.u32() != reply_magic) throw BadReply{"it does not start with the reply header"};
        kind = Kind(r.u32());
        if (kind == Kind::meshes) result = read_file(r);
        else if (kind == Kind::input_error || kind == Kind::internal_error) message = r.str();
        else throw BadReply{"an unknown reply kind"};
        if (r.u32() != end_magic) throw BadReply{"it lacks the end marker"};
    } catch (const TimedOut&) {
        ::kill(pid, SIGKILL);
        reap(pid);
        char secs[32];
        std::snprintf(secs, sizeof secs, "%.3g", timeout.count());
        throw InputError(prefix + "did not finish within " + secs + " s reading this file (stopped)");
    } catch (const BadReply& e) {
        bad = e.what;
    } catch (const std::bad_alloc&) {
        bad = "it does not fit in memory";
    }
    if (!bad.empty() && bad != "it ended early") {
        // The helper is still writing nonsense: stop it. Its end is ours then,
        // not a crash.
        ::kill(pid, SIGKILL);
        killed = true;
    }
    const int status = reap(pid);
    if (!killed && WIFSIGNALED(status))
        throw InputError(prefix + "crashed (signal " + std::to_string(WTERMSIG(status)) + ", " +
                         strsignal(WTERMSIG(status)) + ") reading this file");
    if (!killed && WIFEXITED(status) && WEXITSTATUS(status) != 0)
        throw InputError(prefix + "failed (exit status " + std::to_string(WEXITSTATUS(status)) +
                         ") reading this file");
    if (!bad.empty()) throw InputError(prefix + "sent a malformed reply (" + bad + ")");
    if (kind == Kind::input_error) throw InputError(message);
    if (kind == Kind::internal_error) throw std::runtime_error(message);
    return result;
}

}  // namespace glanz
