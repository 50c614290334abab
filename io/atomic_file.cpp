#include "io/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <utility>

#include "render/stage_stats.h"

namespace cvrsplat::io {
namespace fs = std::filesystem;

namespace {

// make_error for a failed system call: adds errno's text (the context this
// wrapper adds); the file system refused, so the kind is io.
core::Error errno_error(const std::string& path, const char* what) {
  return core::make_error(core::ErrorKind::io, path, std::string(what) + ": " + std::strerror(errno));
}

std::string folder_of(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

// True for ".NAME.tmp-PID-N" (our temporary names); PID is set.
bool parse_temp_name(const std::string& name, long* pid) {
  if (name.size() < 8 || name[0] != '.') return false;
  const size_t at = name.rfind(".tmp-");
  if (at == std::string::npos || at < 2) return false;
  const size_t dash = name.find('-', at + 5);
  if (dash == std::string::npos || dash == at + 5 || dash + 1 == name.size()) return false;
  for (size_t i = at + 5; i < name.size(); ++i)
    if (i != dash && (name[i] < '0' || name[i] > '9')) return false;
  if (dash - (at + 5) > 9) return false;  // no PID has more digits; avoids overflow
  *pid = std::stol(name.substr(at + 5, dash - (at + 5)));
  return *pid > 0;
}

bool process_alive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

// The first write of this process into DIR removes the temporaries of dead processes there.
void clean_folder_once(const std::string& dir) {
  static std::mutex mutex;
  static std::set<std::string> done;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!done.insert(dir).second) return;
  }
  remove_stale_temps(dir);
}

// Creates a fresh temporary next to PATH; returns its name and an open fd.
// O_EXCL|O_NOFOLLOW make the name ours and never a planted link; the
// counter keeps names distinct between threads of this process.
core::Result<std::pair<std::string, int>> create_temp(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..")
    return core::make_error(core::ErrorKind::usage, path, "output path does not name a file");
  const std::string dir = folder_of(path);
  clean_folder_once(dir);
  for (int attempt = 0; attempt < 16; ++attempt) {
    const std::string temp = (fs::path(dir) / ("." + name + ".tmp-" + std::to_string(::getpid()) +
                                               "-" + std::to_string(counter.fetch_add(1))))
                                 .string();
    // 0666 and the umask, as for any file the user creates (mkstemp would force 0600).
    int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return std::pair<std::string, int>(temp, fd);
    if (errno != EEXIST) return errno_error(path, "cannot create a temporary file in its folder");
  }
  return core::make_error(core::ErrorKind::io, path, "cannot find a free temporary file name in its folder");
}

// Writes all of BYTES to FD, then fsync and close, each checked; closes FD in every case.
// Every byte, through short writes and EINTR; the Error names PATH.
core::Status write_all(int fd, const std::string& path, std::span<const uint8_t> bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return errno_error(path, "write");
    }
    done += static_cast<size_t>(n);
  }
  return core::Ok{};
}

core::Status write_sync_close(int fd, const std::string& path, std::span<const uint8_t> bytes) {
  if (auto st = write_all(fd, path, bytes); !st) {
    ::close(fd);
    return st;
  }
  // The data must be on disk before the rename makes it the file (ext4
  // delayed allocation reports ENOSPC here, not in write).
  if (::fsync(fd) != 0) {
    core::Error e = errno_error(path, "fsync");
    ::close(fd);
    return e;
  }
  if (::close(fd) != 0) return errno_error(path, "close");
  return core::Ok{};
}

// The rename itself is durable once the folder's entry is on disk.
core::Status sync_folder(const std::string& dir, const std::string& path) {
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno_error(path, "cannot open its folder to sync it");
  const int r = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  // Some filesystems cannot sync a directory (EINVAL); the rename is then as durable as they allow.
  if (r != 0 && errno != EINVAL) return errno_error(path, "fsync of its folder");
  return core::Ok{};
}

}  // namespace

int remove_stale_temps(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return 0;
  int removed = 0;
  while (dirent* e = ::readdir(d)) {
    long pid = 0;
    const std::string name = e->d_name;
    if (!parse_temp_name(name, &pid) || process_alive(pid)) continue;
    // unlinkat never follows a link; a name that is a directory fails and is left alone.
    if (::unlinkat(::dirfd(d), name.c_str(), 0) == 0) ++removed;
  }
  ::closedir(d);
  return removed;
}

AtomicGroup::~AtomicGroup() {
  for (const Pending& p : pending_) ::unlink(p.temp.c_str());
}

core::Status AtomicGroup::add(const std::string& path, std::span<const uint8_t> bytes) {
  const render::StageTimer io(render::Stage::io);  // --stats: writes, syncs and renames are the io stage
  CVRSPLAT_TRY(temp, create_temp(path));
  auto [name, fd] = std::move(temp);
  if (auto st = write_sync_close(fd, path, bytes); !st) {
    ::unlink(name.c_str());
    return st;
  }
  pending_.push_back({path, std::move(name)});
  return core::Ok{};
}

core::Status AtomicGroup::commit() {
  const render::StageTimer io(render::Stage::io);
  std::set<std::string> folders;
  core::Status result = core::Ok{};
  size_t i = 0;
  for (; i < pending_.size(); ++i) {
    const Pending& p = pending_[i];
    if (::rename(p.temp.c_str(), p.path.c_str()) != 0) {
      result = errno_error(p.path, "cannot rename the temporary file into place");
      break;
    }
    folders.insert(folder_of(p.path));
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(i));
  for (const std::string& dir : folders)
    if (auto st = sync_folder(dir, dir); !st && result)
      result = st;
  return result;  // the destructor removes what was not renamed
}

core::Status write_file_atomic(const std::string& path, std::span<const uint8_t> bytes) {
  AtomicGroup group;
  if (auto st = group.add(path, bytes); !st) return st;
  return group.commit();
}

core::Status check_not_input(const std::string& output, const std::string& input) {
  std::error_code ec1, ec2;
  const fs::path out = fs::weakly_canonical(fs::absolute(output, ec1), ec1);
  const fs::path in = fs::weakly_canonical(fs::absolute(input, ec2), ec2);
  bool same = !ec1 && !ec2 && out == in;
  if (!same) {
    std::error_code ec;
    same = fs::equivalent(output, input, ec) && !ec;  // hard links, bind mounts
  }
  if (same)
    return core::make_error(core::ErrorKind::usage, output, "refusing to overwrite the input file " + input);
  return core::Ok{};
}

}  // namespace cvrsplat::io

namespace cvrsplat::io {

core::Status write_stdout(std::span<const uint8_t> bytes) {
  // A reader that went away (`| head -c 10`) must give EPIPE, an error we
  // report with exit 1, not a SIGPIPE that kills the process mid-file.
  std::signal(SIGPIPE, SIG_IGN);
  std::fflush(stdout);  // nothing of ours may be buffered ahead of the image
  const std::string label = kStdoutLabel;
  CVRSPLAT_RETURN_IF_ERROR(write_all(STDOUT_FILENO, label, bytes));
  // Redirected to a file: its blocks are allocated at fsync (ext4's delayed
  // allocation reports ENOSPC there). Pipes and terminals cannot be synced.
  struct stat st {};
  if (::fstat(STDOUT_FILENO, &st) == 0 && S_ISREG(st.st_mode) && ::fsync(STDOUT_FILENO) != 0)
    return errno_error(label, "fsync");
  // close(2) is the last place a write error can show (NFS); /dev/null then
  // takes fd 1, so a file opened later never receives what goes to stdout.
  const int closed = ::close(STDOUT_FILENO);
  const int close_errno = errno;
  const int null_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null_fd >= 0 && null_fd != STDOUT_FILENO) {
    ::dup2(null_fd, STDOUT_FILENO);
    ::close(null_fd);
  }
  if (closed != 0 && close_errno != EINTR) {
    errno = close_errno;
    return errno_error(label, "close");
  }
  return core::Ok{};
}

}  // namespace cvrsplat::io
