// cvrsplat::core — the one checked way to read an input file.
//
// Every input (a .cvr or .vox, a recipe, alpha.txt, palette.pcx, a PNG) is
// opened with open_input: O_RDONLY | O_NONBLOCK | O_CLOEXEC, so a FIFO or a
// device never blocks the open, then fstat. Anything but a regular file fails
// at once ("is a directory", "not a regular file (FIFO)"), as does a file over
// the caller's size limit; system errors carry their errno text ("cannot
// open: No such file or directory"). Reads are bounded by the size fstat
// reported, so a file that grows while it is read cannot make us allocate more.
//
// The path "-" names standard input (read_file_bytes, and through it the
// .vox, PNG and recipe readers; core::load_cvr too): the stream is read to
// its end (a pipe, a redirected file or a terminal, like cat), bounded by the
// same max_bytes as a file. A longer stream fails (kind limit, "<stdin>: more
// than N bytes, ...") as soon as byte N + 1 arrives, so at most N + 1 bytes
// are ever held, and the buffer grows with what arrived, never to the cap at
// once. Errors and metadata label it "<stdin>". It can be read once per
// process: a second "-" is refused (kind usage) instead of reading nothing.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"

namespace cvrsplat::core {

// Largest input read whole unless a caller says otherwise: a .cvr's FILE size
// is a u32 (cvr-format §1.1), so nothing larger can be one.
inline constexpr uint64_t kMaxInputBytes = 0xFFFFFFFFull;

inline constexpr const char* kStdinPath = "-";
inline constexpr const char* kStdinLabel = "<stdin>";
inline bool is_stdin_path(const std::string& path) { return path == kStdinPath; }
// The name of an input in messages: "<stdin>" for "-", else the path.
inline std::string input_label(const std::string& path) { return is_stdin_path(path) ? kStdinLabel : path; }

class InputFile {
 public:
  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  const std::string& path() const { return path_; }
  uint64_t size() const { return size_; }
  // Exactly out.size() bytes from offset; an error if the file ends first.
  Status read_at(uint64_t offset, std::span<uint8_t> out) const;
  // The whole file (size() bytes).
  Result<std::vector<uint8_t>> read_all() const;

 private:
  friend Result<InputFile> open_input(const std::string& path, uint64_t max_bytes);
  InputFile(int fd, std::string path, uint64_t size) : fd_(fd), path_(std::move(path)), size_(size) {}
  int fd_ = -1;
  std::string path_;
  uint64_t size_ = 0;
};

Result<InputFile> open_input(const std::string& path, uint64_t max_bytes = kMaxInputBytes);

// open_input + read_all; "-" reads standard input (see above).
Result<std::vector<uint8_t>> read_file_bytes(const std::string& path, uint64_t max_bytes = kMaxInputBytes);

// Appends FD's bytes to OUT until it holds WANT bytes or the stream ends
// (a short OUT then means end of stream); read errors name LABEL. The
// standard-input reader, exposed for tests (a pipe with a small cap).
Status read_stream_until(int fd, const std::string& label, std::vector<uint8_t>& out, uint64_t want);
// All of FD to its end, at most MAX_BYTES (else kind limit, see above).
Result<std::vector<uint8_t>> read_stream(int fd, const std::string& label, uint64_t max_bytes);
// The once-only standard input: the first call reads fd 0 with read_stream,
// a second one fails (kind usage). Used by read_file_bytes and load_cvr.
Result<std::vector<uint8_t>> read_stdin(uint64_t max_bytes = kMaxInputBytes);
// Claims standard input without reading it (load_cvr reads it in two steps);
// the kind-usage Error when it was claimed before.
Status claim_stdin();

}  // namespace cvrsplat::core
