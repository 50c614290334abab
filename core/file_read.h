// cvrsplat::core — the one checked way to read an input file.
//
// Every input (a .cvr or .vox, a recipe, alpha.txt, palette.pcx, a PNG) is
// opened with open_input: O_RDONLY | O_NONBLOCK | O_CLOEXEC, so a FIFO or a
// device never blocks the open, then fstat. Anything but a regular file fails
// at once ("is a directory", "not a regular file (FIFO)"), as does a file over
// the caller's size limit; system errors carry their errno text ("cannot
// open: No such file or directory"). Reads are bounded by the size fstat
// reported, so a file that grows while it is read cannot make us allocate more.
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

// open_input + read_all.
Result<std::vector<uint8_t>> read_file_bytes(const std::string& path, uint64_t max_bytes = kMaxInputBytes);

}  // namespace cvrsplat::core
