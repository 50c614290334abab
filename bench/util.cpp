#include "bench/util.h"

#include "units/game_dir.h"

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace cvrsplat::bench {
std::string smac_dir() {
  const char* e = std::getenv("CVRSPLAT_SMAC");
  std::string p = (e && *e) ? e : CVRSPLAT_DEFAULT_SMAC;
  std::error_code ec;
  return fs::is_directory(p, ec) ? p : std::string{};
}

std::vector<std::string> real_files() {
  const std::string dir = smac_dir();
  if (dir.empty()) return {};
  auto game = units::GameDir::open(dir);
  return game ? game->with_extension(".cvr") : std::vector<std::string>{};
}

std::string real_file(const std::string& name) {
  const std::string dir = smac_dir();
  if (dir.empty()) return {};
  auto game = units::GameDir::open(dir);
  return game ? game->find(name) : std::string{};
}

}  // namespace cvrsplat::bench
