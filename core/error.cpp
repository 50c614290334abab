#include <cstdio>

#include "core/result.h"

namespace cvrsplat::core {

std::string Error::to_string() const {
  std::string s;
  if (!file.empty()) s += file + ": ";
  if (!chunk_path.empty()) s += chunk_path + " ";
  char buf[32];
  std::snprintf(buf, sizeof buf, "@0x%llx: ", static_cast<unsigned long long>(offset));
  s += buf;
  s += message;
  return s;
}

}  // namespace cvrsplat::core
