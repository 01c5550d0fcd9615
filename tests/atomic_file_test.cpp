// core/atomic_file.h: a real full disk, targets that are links or special
// files, names at NAME_MAX, and the removal of temporary files that dead
// processes left.
#include "test_util.h"

#include "core/atomic_file.h"
#include "render/image_output.h"

#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <set>
#include <span>
#include <string>
#include <vector>

#include <utime.h>

using namespace glanz;
using namespace glanz::test;

namespace {

std::span<const unsigned char> bytes_of(const std::string& s) {
    return {reinterpret_cast<const unsigned char*>(s.data()), s.size()};
}

// The InputError message of write_file_atomically(path, text), or "".
std::string write_error(const fs::path& path, const std::string& text) {
    return input_error_of([&] { write_file_atomically(path, bytes_of(text)); });
}

void expect_contains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "no \"" << part << "\" in: " << text;
}

// The PID of a process that has ended (a child, reaped); the kernel does not
// hand a PID out again until the PID space wraps, far beyond a test's span.
pid_t dead_pid() {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return child;
}

void set_age(const fs::path& file, std::time_t seconds) {
    struct utimbuf t;
    t.actime = t.modtime = std::time(nullptr) - seconds;
    ASSERT_EQ(::utime(file.c_str(), &t), 0);
}

// A tmpfs of 64 KiB mounted for one test, or a reason why none could be.
class SmallDisk {
public:
    SmallDisk() {
        if (::mount("tmpfs", dir_.path().c_str(), "tmpfs", 0, "size=64k") == 0) mounted_ = true;
        else why_ = std::string("cannot mount a tmpfs (") + std::strerror(errno) + "; needs root or CAP_SYS_ADMIN)";
    }
    ~SmallDisk() {
        if (mounted_) ::umount2(dir_.path().c_str(), MNT_DETACH);
    }
    bool mounted() const { return mounted_; }
    const std::string& why() const { return why_; }
    fs::path operator/(const std::string& name) const { return dir_ / name; }
    const fs::path& path() const { return dir_.path(); }

private:
    TempDir dir_;
    bool mounted_ = false;
    std::string why_;
};

// Every write of one scope under a temporary name, or none (the default
// where the filesystem has O_TMPFILE, as the test directories' do).
class NamedTemporaries {
public:
    explicit NamedTemporaries(bool named) : before_(named_temporary_files()) { named_temporary_files() = named; }
    ~NamedTemporaries() { named_temporary_files() = before_; }
    NamedTemporaries(const NamedTemporaries&) = delete;
    NamedTemporaries& operator=(const NamedTemporaries&) = delete;

private:
    bool before_;
};

Film noise_film(int width, int height, unsigned seed) {
    Film f;
    f.width = width;
    f.height = height;
    f.color.resize(std::size_t(width) * height);
    unsigned x = seed;
    auto next = [&] {
        x = x * 1664525u + 1013904223u;
        return float(x >> 8) / float(1 << 24);
    };
    for (Color& c : f.color) c = Color(next(), next(), next());
    return f;
}

void expect_full_disk_keeps_the_earlier_file() {
    const SmallDisk disk;
    if (!disk.mounted()) GTEST_SKIP() << disk.why();
    const Scene scene;
    const ImageMetadata meta;
    for (const char* ext : {".exr", ".png", ".jpg", ".tif"}) {
        const fs::path out = disk / (std::string("out") + ext);
        write_image(noise_film(8, 8, 1), scene, out, meta);
        const std::string before = read_bytes(out);
        ASSERT_FALSE(before.empty());
        {
            std::ofstream fill(disk / "fill", std::ios::binary);
            fill << std::string(40 * 1024, 'x');
        }
        const std::set<std::string> files = listing(disk.path());
        const std::string err =
            input_error_of([&] { write_image(noise_film(160, 160, 2), scene, out, meta); });
        EXPECT_EQ(err, out.string() + ": no space left on device") << ext;
        EXPECT_TRUE(read_bytes(out) == before) << ext;
        EXPECT_EQ(listing(disk.path()), files) << ext;
        fs::remove(disk / "fill");
        fs::remove(out);
    }
    const fs::path text = disk / "stats.json";
    write_file_atomically(text, bytes_of("{}\n"));
    EXPECT_EQ(write_error(text, std::string(80 * 1024, ' ')), text.string() + ": no space left on device");
    EXPECT_EQ(read_bytes(text), "{}\n");
    EXPECT_EQ(listing(disk.path()), (std::set<std::string>{"stats.json"}));
}

}  // namespace

// A real full disk, for every format and for a plain file: the write fails
// with the system's ENOSPC message, the earlier file stays and no temporary
// file is left. Noise hardly compresses, so a 160×160 image (75 KiB of 8-bit
// data; as JPEG at quality 95 still over 24 KiB) does not fit beside a
// 40 KiB filler. Both ways of writing: without a name, and under a
// temporary one.
TEST(AtomicFile, RealFullDiskKeepsTheEarlierFile) {
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        const NamedTemporaries way(named);
        expect_full_disk_keeps_the_earlier_file();
    }
}

// Through a symbolic link (and a link to a link) the target is replaced and
// the links stay; the temporary file is made beside the target, in its
// directory, and none is left in either, written either way.
TEST(AtomicFile, WritesThroughSymbolicLinks) {
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        const NamedTemporaries way(named);
        const TempDir links, real;
        write_text(real / "target.json", "old");
        fs::create_symlink(real / "target.json", links / "link.json");
        fs::create_symlink("link.json", links / "link2.json");  // relative, resolved from its directory
        write_file_atomically(links / "link2.json", bytes_of("new"));
        EXPECT_TRUE(fs::is_symlink(links / "link.json"));
        EXPECT_TRUE(fs::is_symlink(links / "link2.json"));
        EXPECT_EQ(read_bytes(real / "target.json"), "new");
        EXPECT_EQ(listing(links.path()), (std::set<std::string>{"link.json", "link2.json"}));
        EXPECT_EQ(listing(real.path()), (std::set<std::string>{"target.json"}));
        // A dangling link makes its target, as a shell's > does.
        fs::create_symlink(real / "fresh.json", links / "dangling.json");
        write_file_atomically(links / "dangling.json", bytes_of("made"));
        EXPECT_TRUE(fs::is_symlink(links / "dangling.json"));
        EXPECT_EQ(read_bytes(real / "fresh.json"), "made");
        // A loop is an error, not a hang.
        fs::create_symlink("loop_b", links / "loop_a");
        fs::create_symlink("loop_a", links / "loop_b");
        expect_contains(write_error(links / "loop_a", "x"), "too many levels of symbolic links");
    }
}

// FIFOs, devices, sockets and directories are refused before anything is
// written, and stay what they were; check_output_path refuses them too, so
// that a render fails before it starts.
TEST(AtomicFile, RefusesSpecialFiles) {
    const TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "fifo.png").c_str(), 0600), 0);
    expect_contains(write_error(dir / "fifo.png", "x"), "is a FIFO");
    expect_contains(input_error_of([&] { check_output_path(dir / "fifo.png"); }), "is a FIFO");
    EXPECT_TRUE(fs::is_fifo(dir / "fifo.png"));
    // A device node of its own (the null device's numbers), never a system
    // one: a writer that replaced its target would destroy it.
    std::set<std::string> made = {"fifo.png", "sub.png", "s.json"};
    if (::mknod((dir / "null.json").c_str(), S_IFCHR | 0600, makedev(1, 3)) == 0) {
        expect_contains(write_error(dir / "null.json", "x"), "null.json: is a character device");
        EXPECT_TRUE(fs::is_character_file(dir / "null.json"));
        fs::create_symlink("null.json", dir / "null.png");
        expect_contains(input_error_of([&] { check_output_path(dir / "null.png"); }), "is a character device");
        EXPECT_TRUE(fs::is_symlink(dir / "null.png"));
        EXPECT_TRUE(fs::is_character_file(dir / "null.json"));
        made.insert({"null.json", "null.png"});
    } else {
        std::printf("no device node case: mknod failed (%s)\n", std::strerror(errno));
    }
    fs::create_directory(dir / "sub.png");
    expect_contains(write_error(dir / "sub.png", "x"), "is a directory");
    const int sock = ::socket(AF_UNIX, SOCK_STREAM, 0);
    ASSERT_GE(sock, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    const std::string sp = (dir / "s.json").string();
    ASSERT_LT(sp.size(), sizeof addr.sun_path);
    std::memcpy(addr.sun_path, sp.c_str(), sp.size() + 1);
    ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    expect_contains(write_error(dir / "s.json", "x"), "is a socket");
    ::close(sock);
    EXPECT_EQ(listing(dir.path()), made);
    expect_contains(write_error(dir / "nodir" / "x.json", "x"), "does not exist");
}

// A name of 250 characters (NAME_MAX is 255) is written, though
// ".NAME.tmpPID.EXT" would be too long: the temporary name is cut to 255
// with a hash of the whole name, and distinct long names get distinct ones.
TEST(AtomicFile, LongestNamesWork) {
    const TempDir dir;
    const std::string a = std::string(246, 'a') + ".png", b = std::string(245, 'a') + "b.png";
    ASSERT_EQ(a.size(), 250u);
    for (std::size_t len : {std::size_t(255), a.size()}) {
        const fs::path out = dir / (std::string(len - 4, 'c') + ".png");
        write_image(noise_film(4, 4, 3), Scene{}, out, ImageMetadata{});
        EXPECT_TRUE(fs::is_regular_file(out));
        fs::remove(out);
    }
    const fs::path ta = temporary_path_for(dir / a), tb = temporary_path_for(dir / b);
    EXPECT_LE(ta.filename().string().size(), 255u);
    EXPECT_NE(ta, tb);
    EXPECT_EQ(ta.extension(), ".png");
    EXPECT_EQ(ta.filename().string()[0], '.');
    // Short names keep the readable form.
    EXPECT_EQ(temporary_path_for(dir / "out.png").filename().string(), ".out.tmp" + std::to_string(::getpid()) + ".png");
    EXPECT_EQ(listing(dir.path()), std::set<std::string>{});
    // A file of the longest names replaced, by way of its cut temporary
    // name, either way.
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        const NamedTemporaries way(named);
        write_file_atomically(dir / a, bytes_of("first"));
        write_file_atomically(dir / a, bytes_of("second"));
        EXPECT_EQ(read_bytes(dir / a), "second");
        EXPECT_EQ(listing(dir.path()), std::set<std::string>{a});
        fs::remove(dir / a);
    }
}

// The number of files this process has open.
int open_files() {
    int n = 0;
    for (const auto& e : fs::directory_iterator("/proc/self/fd")) n += !e.path().empty();
    return n;
}

// A target whose path fits PATH_MAX but whose temporary name does not: a
// new file is written (the unnamed way links it to its name directly); a
// replacement is an error naming the path, either way, the earlier file
// stays, and no file is left open (the unnamed file is written by then).
TEST(AtomicFile, ATemporaryNamePastPathMaxIsAnErrorAndLeavesNoOpenFile) {
    const TempDir dir;
    fs::path deep = dir.path();
    while (deep.native().size() < PATH_MAX - 300) {
        deep /= std::string(200, 'd');
        fs::create_directory(deep);
    }
    const fs::path target = deep / (std::string(PATH_MAX - 12 - deep.native().size(), 'n') + ".png");
    ASSERT_LT(target.native().size(), std::size_t(PATH_MAX));
    ASSERT_GE(temporary_path_for(target).native().size(), std::size_t(PATH_MAX));
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        const NamedTemporaries way(named);
        fs::remove(target);
        if (!named) {
            write_file_atomically(target, bytes_of("new"));
            EXPECT_EQ(read_bytes(target), "new");
        } else {
            write_text(target, "new");
        }
        const int before = open_files();
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(write_error(target, std::string(1 << 16, 'x')), target.string() + ": the path is too long");
        EXPECT_EQ(open_files(), before);
        EXPECT_EQ(read_bytes(target), "new");
        EXPECT_EQ(listing(deep), std::set<std::string>{target.filename().string()});
    }
}

// Temporary files of this naming beside a target are removed by a write
// that replaces it (and by every named write: a filesystem without
// O_TMPFILE) when their PID is not running or they are older than a day;
// fresh ones of running processes (PID 1, the parent), another target's and
// other files stay.
TEST(AtomicFile, RemovesStaleTemporaryFiles) {
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        const NamedTemporaries way(named);
        const TempDir dir;
        const std::string dead = std::to_string(dead_pid());
        const std::string long_name = std::string(246, 'l') + ".png";
        const std::string long_tmp = temporary_path_for(dir / long_name).filename().string();
        const std::string mine = std::to_string(::getpid()), parent = std::to_string(::getppid());
        const std::string long_dead = long_tmp.substr(0, long_tmp.size() - mine.size() - 4) + dead + ".png";
        for (const std::string& target : std::vector<std::string>{"out.png", "old.png", "young.png", long_name})
            write_text(dir / target, "earlier");
        for (const std::string& name : std::vector<std::string>{".out.tmp" + dead + ".png", ".out.tmp1.png", ".out.tmp1x.png",
                                        ".out.tmp" + dead + ".exr", ".other.tmp" + dead + ".png", "out.tmp" + dead + ".png",
                                        ".out.tmp" + parent + ".png", long_dead})
            write_text(dir / name, "stale");
        write_text(dir / ".old.tmp1.png", "stale");  // PID 1 runs, but the file is two days old
        set_age(dir / ".old.tmp1.png", 2 * 24 * 3600);
        write_text(dir / ".young.tmp1.png", "kept");  // an hour old and PID 1 runs
        set_age(dir / ".young.tmp1.png", 3600);
        write_file_atomically(dir / "out.png", bytes_of("a"));
        write_file_atomically(dir / "old.png", bytes_of("b"));
        write_file_atomically(dir / "young.png", bytes_of("c"));
        write_file_atomically(dir / long_name, bytes_of("d"));
        EXPECT_EQ(read_bytes(dir / "out.png"), "a");
        EXPECT_EQ(listing(dir.path()),
                  (std::set<std::string>{"out.png", "old.png", "young.png", long_name, ".out.tmp1.png", ".out.tmp1x.png",
                                         ".out.tmp" + dead + ".exr", ".other.tmp" + dead + ".png", "out.tmp" + dead + ".png",
                                         ".out.tmp" + parent + ".png", ".young.tmp1.png"}));
    }
}

// A replaced file keeps its permission bits, and a new one has those of
// the process's umask, written either way.
TEST(AtomicFile, KeepsThePermissionsOfTheFileItReplaces) {
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        const NamedTemporaries way(named);
        const TempDir dir;
        write_text(dir / "x.json", "old");
        fs::permissions(dir / "x.json", fs::perms(0640));
        write_file_atomically(dir / "x.json", bytes_of("new"));
        EXPECT_EQ(read_bytes(dir / "x.json"), "new");
        EXPECT_EQ(fs::status(dir / "x.json").permissions() & fs::perms::all, fs::perms(0640));
        const mode_t mask = ::umask(027);
        write_file_atomically(dir / "new.json", bytes_of("made"));
        ::umask(mask);
        EXPECT_EQ(read_bytes(dir / "new.json"), "made");
        EXPECT_EQ(fs::status(dir / "new.json").permissions() & fs::perms::all, fs::perms(0640));
        EXPECT_EQ(listing(dir.path()), (std::set<std::string>{"x.json", "new.json"}));
    }
}

// A file with the set-user-ID and set-group-ID bits keeps them when a user
// other than root replaces it, either way: such a user's write(2) clears
// them, so the permissions are set after the bytes. Run as root, the test
// writes as the user `nobody` (65534) in a child process.
TEST(AtomicFile, KeepsTheSetIdBitsOfAFileAnotherUserReplaces) {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root, to write as another user";
    for (const bool named : {false, true}) {
        SCOPED_TRACE(named ? "named" : "unnamed");
        const TempDir dir;
        const uid_t nobody = 65534;
        ASSERT_EQ(::chown(dir.path().c_str(), nobody, nobody), 0);
        const fs::path file = dir / "tool.bin";
        write_text(file, "old");
        ASSERT_EQ(::chown(file.c_str(), nobody, nobody), 0);
        ASSERT_EQ(::chmod(file.c_str(), 06755), 0);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            named_temporary_files() = named;
            if (::setgid(nobody) != 0 || ::setuid(nobody) != 0) ::_exit(3);
            if (::access(dir.path().c_str(), W_OK | X_OK) != 0) ::_exit(5);  // a parent closed to other users
            try {
                write_file_atomically(file, bytes_of(std::string(1 << 12, 'n')));
            } catch (...) {
                ::_exit(4);
            }
            ::_exit(0);
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        if (WIFEXITED(status) && WEXITSTATUS(status) == 5)
            GTEST_SKIP() << dir.path() << ": a parent directory is closed to other users";
        ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child's status " << status;
        struct stat st {};
        ASSERT_EQ(::stat(file.c_str(), &st), 0);
        EXPECT_EQ(st.st_mode & 07777, 06755u);
        EXPECT_EQ(st.st_uid, nobody);
        EXPECT_EQ(read_bytes(file), std::string(1 << 12, 'n'));
    }
}
