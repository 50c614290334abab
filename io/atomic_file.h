// cvrsplat::io — output files that appear whole or not at all, and
// survive a crash once reported written.
//
// Every output is first written to a new temporary file in the target's own
// folder, ".NAME.tmp-PID-N", created with O_CREAT|O_EXCL|O_NOFOLLOW (never
// an existing file, never through a symlink planted at that name, mode 0666
// less the umask). Every write(2), the fsync(2) and the close(2) are
// checked; only then is the temporary renamed over the target and the
// folder fsynced, so a reader never sees a half-written file, a failed
// write (full disk: ENOSPC, file size limit: EFBIG) leaves the previous
// file untouched, and a file reported written survives a power loss. On any
// failure the temporaries are removed and the Error names the target path
// and the system's text for the errno (e.g. "No space left on device").
//
// Temporaries left by a process that was killed are removed by the next
// process that writes into the same folder: the first write into a folder
// removes every ".NAME.tmp-PID-N" there whose PID is not a live process.
// Nothing here throws.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"

namespace cvrsplat::io {

// Writes BYTES to PATH atomically and durably.
core::Status write_file_atomic(const std::string& path, std::span<const uint8_t> bytes);

// Files committed together (a sheet's PNGs and JSONs, docs/sheets.md): add()
// writes each to its own temporary at once; commit() renames them into place
// in the order they were added, then fsyncs their folders. A crash or a
// failed rename in commit() can leave the first files new and the rest old,
// which is why a sheet's JSON, added last, names its PNGs' SHA-256. An
// uncommitted group removes its temporaries when destroyed.
class AtomicGroup {
 public:
  AtomicGroup() = default;
  AtomicGroup(const AtomicGroup&) = delete;
  AtomicGroup& operator=(const AtomicGroup&) = delete;
  ~AtomicGroup();

  core::Status add(const std::string& path, std::span<const uint8_t> bytes);
  core::Status commit();

 private:
  struct Pending {
    std::string path, temp;
  };
  std::vector<Pending> pending_;
};

// "-" as an output path (`render -o -`): the file goes to standard output.
inline constexpr const char* kStdoutLabel = "<stdout>";
inline bool is_stdout_path(const std::string& path) { return path == "-"; }

// BYTES to standard output, unbuffered. SIGPIPE is ignored from then on, so
// a reader that went away is EPIPE, an Error, not a kill; every write(2), an
// fsync(2) when stdout is a regular file (a full disk: ENOSPC) and the final
// close(2) are checked, and the Error names "<stdout>" and the errno text.
// Standard output is then /dev/null: call it once, as the process's last output.
core::Status write_stdout(std::span<const uint8_t> bytes);

// Removes the temporaries of dead processes in DIR (see above); returns how
// many were removed. Run once per folder and process by the writers; exposed
// for tests.
int remove_stale_temps(const std::string& dir);

// Error when OUTPUT names the same file as INPUT (same path after making both
// absolute and normal, or the same existing inode), so a command never
// overwrites what it is reading.
core::Status check_not_input(const std::string& output, const std::string& input);

}  // namespace cvrsplat::io
