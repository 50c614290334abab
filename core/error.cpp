#include <cerrno>
#include <cstdio>

#include "core/result.h"
#include "core/text.h"

namespace cvrsplat::core {

const char* kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::format: return "format";
    case ErrorKind::io: return "io";
    case ErrorKind::limit: return "limit";
    case ErrorKind::not_found: return "not_found";
    case ErrorKind::usage: return "usage";
  }
  return "format";
}

ErrorKind errno_kind(int err) {
  return err == ENOENT || err == ENOTDIR ? ErrorKind::not_found : ErrorKind::io;
}

std::string Error::to_string() const {
  std::string s;
  if (!file.empty()) s += file + ": ";
  // The offset is printed with a chunk path, or when it is not 0: an error
  // about a whole file (cannot open, not a .cvr) has neither.
  if (!chunk_path.empty()) s += chunk_path + " ";
  if (!chunk_path.empty() || offset != 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "@0x%llx: ", static_cast<unsigned long long>(offset));
    s += buf;
  }
  s += message;
  // Paths and names in messages come from outside: shown as valid UTF-8
  // with control characters escaped (core/text.h), wherever it is printed.
  return printable(s);
}

}  // namespace cvrsplat::core
