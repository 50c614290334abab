#include "bench/util.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace cvrsplat::bench {
namespace {
std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

std::string smac_dir() {
  const char* e = std::getenv("CVRSPLAT_SMAC");
  std::string p = (e && *e) ? e : CVRSPLAT_DEFAULT_SMAC;
  std::error_code ec;
  return fs::is_directory(p, ec) ? p : std::string{};
}

std::vector<std::string> real_files() {
  std::vector<std::string> out;
  const std::string dir = smac_dir();
  std::error_code ec;
  if (dir.empty()) return out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (lower(e.path().extension().string()) == ".cvr") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string real_file(const std::string& name) {
  for (const auto& f : real_files())
    if (lower(fs::path(f).filename().string()) == lower(name)) return f;
  return {};
}

}  // namespace cvrsplat::bench
