#pragma once
// Files are written beside their target, without a name (O_TMPFILE) or
// under a temporary one, and put in place when complete, so a failure never
// leaves a half-written file or destroys an earlier one. glanz writes the bytes itself (write(2), fsync,
// close, each checked), because the image libraries drop some write errors.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace glanz {

// Where a write to `path` lands: the final target of a chain of symbolic
// links (the links stay), or `path` itself. A target that exists and is not
// a regular file (FIFO, device, socket, directory) is an InputError, as is a
// missing directory.
std::filesystem::path resolve_output_target(const std::filesystem::path& path);

// Whether two paths name one file: the same inode when both exist, else the
// same place once links are followed. An output is checked against the
// files a command reads with it, so that no write replaces one of them.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// A file a command writes or reads, as its messages name it: what it is
// ("the -o image out.png") and, for a file it writes, the option that gave
// it ("-o out.png").
struct CommandFile {
    std::filesystem::path path;
    std::string noun, option;
};

// InputError "OPTION: is NOUN" for the first of `writes` that is one of
// `reads` or an earlier write (same_file): no output of a command replaces
// a file it reads, or another of its outputs.
void check_writes(const std::vector<CommandFile>& writes, const std::vector<CommandFile>& reads);

// ".NAME.tmpPID.EXT" in the target's directory; the extension stays last so
// that the name says what the file is. When that name would exceed NAME_MAX
// the stem is cut and a hash of the whole name added, so that every valid
// target name has a valid temporary name.
std::filesystem::path temporary_path_for(const std::filesystem::path& target);

// Removes temporary files of the naming above beside `target` that a dead
// process left: their PID is not running, or they are older than a day.
void remove_stale_temporaries(const std::filesystem::path& target);

// Writes `bytes` to `path` (through symbolic links) by way of a temporary
// file: every write(2), the fsync and the close are checked, then the file
// is put in place. The file has no name while it is written where the
// filesystem can do that (O_TMPFILE: ext4, XFS, Btrfs, tmpfs); it is then
// linked to the target's name, or, where a file is to be replaced, to the
// temporary name and renamed over it. Elsewhere (or where the system cannot
// link such a file: no /proc) it is written under the temporary name.
// remove_stale_temporaries runs before every named write and before a
// replacement on the unnamed way. Any failure removes the
// temporary file and throws InputError "PATH: reason" (a full disk or an
// unwritable place is the environment's, like a bad path); the earlier file
// stays as it was. A temporary name is removed on SIGINT, SIGTERM and SIGHUP
// too.
void write_file_atomically(const std::filesystem::path& path, std::span<const unsigned char> bytes);

// Writes `bytes` to standard output with write(2), checked; the name in an
// error is "standard output".
void write_standard_output(std::span<const unsigned char> bytes);

// Faults for testing, never set in normal use. The file that
// write_file_atomically writes takes this many bytes and then fails with
// ENOSPC, as a full disk does (GLANZ_WRITE_FAULT_AFTER_BYTES, read once, so
// that the executable can be tested too).
std::optional<std::uint64_t>& write_fault_after_bytes();
// The write stops for up to 10 s once this many bytes are in the temporary
// file, so that a test can send a signal at a known moment
// (GLANZ_WRITE_PAUSE_AFTER_BYTES).
std::optional<std::uint64_t>& write_pause_after_bytes();
// Every write under a temporary name, as on a filesystem without O_TMPFILE
// (GLANZ_NAMED_TEMPORARY_FILES=1).
bool& named_temporary_files();

}  // namespace glanz
