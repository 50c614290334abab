// cvrsplat::io — output files that appear whole or not at all.
//
// Every output is first written to a new temporary file in the target's own
// folder (".NAME.tmp-PID-N", created exclusively) and then renamed over the
// target, so a reader never sees a half-written file and a failed write
// leaves the previous file untouched. On any failure the temporary file is
// removed and the Error names the target path. No fsync: the rename is for
// atomicity against readers and crashes of this process, not power loss.
// Nothing here throws.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "core/result.h"

namespace cvrsplat::io {

// Writes BYTES to PATH atomically.
core::Status write_file_atomic(const std::string& path, std::span<const uint8_t> bytes);

// Runs WRITER with the path of an empty temporary file next to PATH; WRITER
// writes the whole output there (it may truncate or reopen it) and returns
// its status. On success the temporary file is renamed to PATH. An exception
// escaping WRITER is turned into an Error.
using TempWriter = std::function<core::Status(const std::string& temp_path)>;
core::Status write_atomic(const std::string& path, const TempWriter& writer);

// Error when OUTPUT names the same file as INPUT (same path after making both
// absolute and normal, or the same existing inode), so a command never
// overwrites what it is reading.
core::Status check_not_input(const std::string& output, const std::string& input);

}  // namespace cvrsplat::io
