// Checked input reading (see file_read.h): one open + fstat decides whether a
// path is a regular file before any byte is read or any buffer is sized.
#include "core/file_read.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <utility>

namespace cvrsplat::core {
namespace {

// make_error for a failed system call: adds errno's text (the context this wrapper adds).
Error sys_error(const std::string& path, const char* what, int err) {
  return make_error(errno_kind(err), path, std::string(what) + ": " + std::strerror(err));
}

const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "FIFO";
  if (S_ISCHR(mode)) return "character device";
  if (S_ISBLK(mode)) return "block device";
  if (S_ISSOCK(mode)) return "socket";
  return "special file";
}

}  // namespace

InputFile::InputFile(InputFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)), size_(other.size_) {}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    size_ = other.size_;
  }
  return *this;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

Result<InputFile> open_input(const std::string& path, uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  // It does not change reads of a regular file, the only kind we go on with.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return sys_error(path, "cannot open", errno);
  InputFile file(fd, path, 0);
  struct stat st {};
  if (::fstat(fd, &st) != 0) return sys_error(path, "cannot stat", errno);
  if (S_ISDIR(st.st_mode)) return make_error(ErrorKind::io, path, "is a directory");
  if (!S_ISREG(st.st_mode))
    return make_error(ErrorKind::io, path, std::string("not a regular file (") + kind_of(st.st_mode) + ")");
  if (st.st_size < 0 || uint64_t(st.st_size) > max_bytes)
    return make_error(ErrorKind::limit, path,
                      "file of " + std::to_string(st.st_size) + " bytes is over the limit of " +
                          std::to_string(max_bytes) + " bytes for this input");
  file.size_ = uint64_t(st.st_size);
  return file;
}

Status InputFile::read_at(uint64_t offset, std::span<uint8_t> out) const {
  size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::pread(fd_, out.data() + done, out.size() - done, off_t(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return sys_error(path_, "read failed", errno);
    if (n == 0)
      return make_error(ErrorKind::io, path_, {}, offset + done,
                        "file ended after " + std::to_string(offset + done) + " bytes, " +
                            std::to_string(offset + out.size()) + " expected (it shrank while read)");
    done += size_t(n);
  }
  return Ok{};
}

Result<std::vector<uint8_t>> InputFile::read_all() const {
  std::vector<uint8_t> bytes(size_);
  CVRSPLAT_RETURN_IF_ERROR(read_at(0, bytes));
  return bytes;
}

Status read_stream_until(int fd, const std::string& label, std::vector<uint8_t>& out, uint64_t want) {
  // Blocks of 64 KiB doubling to 8 MiB, each zero-filled once and joined at
  // the end: no byte is cleared or copied twice (growing one vector by
  // resize clears its free room on every short pipe read, quadratic), and
  // memory follows what arrived, never the cap.
  struct Block {
    std::vector<uint8_t> bytes;
    size_t used = 0;
  };
  std::vector<Block> blocks;
  uint64_t total = out.size();
  size_t next = 64 * 1024;
  Status status = Ok{};
  while (total < want) {
    if (blocks.empty() || blocks.back().used == blocks.back().bytes.size()) {
      blocks.push_back(Block{std::vector<uint8_t>(size_t(std::min<uint64_t>(next, want - total))), 0});
      next = std::min<size_t>(2 * next, 8u << 20);
    }
    Block& b = blocks.back();
    const ssize_t n = ::read(fd, b.bytes.data() + b.used, b.bytes.size() - b.used);
    const int err = errno;
    if (n > 0) {
      b.used += size_t(n), total += uint64_t(n);
      continue;
    }
    if (n == 0) break;
    if (err == EINTR) continue;
    if (err == EAGAIN || err == EWOULDBLOCK) {  // a non-blocking stdin we inherited: wait
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, -1) >= 0 || errno == EINTR) continue;
      status = make_error(ErrorKind::io, label, std::string("poll failed: ") + std::strerror(errno));
    } else {
      status = make_error(ErrorKind::io, label, std::string("read failed: ") + std::strerror(err));
    }
    break;
  }
  // Each block is freed once copied (the large ones are mmap'd, so the
  // memory goes back at once): the join peaks near what arrived, not twice it.
  out.reserve(size_t(total));
  for (Block& b : blocks) {
    out.insert(out.end(), b.bytes.begin(), b.bytes.begin() + ptrdiff_t(b.used));
    std::vector<uint8_t>().swap(b.bytes);
  }
  return status;
}

Result<std::vector<uint8_t>> read_stream(int fd, const std::string& label, uint64_t max_bytes) {
  std::vector<uint8_t> bytes;
  // One byte past the cap tells a stream of exactly MAX_BYTES from a longer one.
  CVRSPLAT_RETURN_IF_ERROR(read_stream_until(fd, label, bytes, max_bytes < UINT64_MAX ? max_bytes + 1 : max_bytes));
  if (bytes.size() > max_bytes)
    return make_error(ErrorKind::limit, label, "more than " + std::to_string(max_bytes) +
                                                   " bytes, over the limit of " + std::to_string(max_bytes) +
                                                   " bytes for this input");
  return bytes;
}

Status claim_stdin() {
  static std::atomic<bool> claimed{false};
  if (claimed.exchange(true))
    return make_error(ErrorKind::usage, kStdinLabel, "standard input is already read by another input (give - once)");
  return Ok{};
}

Result<std::vector<uint8_t>> read_stdin(uint64_t max_bytes) {
  CVRSPLAT_RETURN_IF_ERROR(claim_stdin());
  return read_stream(STDIN_FILENO, kStdinLabel, max_bytes);
}

Result<std::vector<uint8_t>> read_file_bytes(const std::string& path, uint64_t max_bytes) {
  if (is_stdin_path(path)) return read_stdin(max_bytes);
  CVRSPLAT_TRY(f, open_input(path, max_bytes));
  return f.read_all();
}

}  // namespace cvrsplat::core
