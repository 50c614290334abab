#include "units/game_dir.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/cvr_read.h"

namespace fs = std::filesystem;

namespace cvrsplat::units {
namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

core::Result<GameDir> GameDir::open(const std::string& folder) {
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  if (!fs::is_directory(status))
    return core::make_error(
        status.type() == fs::file_type::not_found ? core::ErrorKind::not_found : core::ErrorKind::io, folder,
        "not a folder (expected the game installation)");
  GameDir out;
  out.folder_ = folder;
  fs::directory_iterator it(folder, ec), end;
  if (ec) return core::make_error(core::ErrorKind::io, folder, "cannot list the folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) return core::make_error(core::ErrorKind::io, folder, "cannot list the folder: " + ec.message());
    const std::string name = it->path().filename().string();
    auto [pos, inserted] = out.by_lower_.emplace(lower(name), name);
    if (!inserted && name < pos->second) pos->second = name;  // same name up to case: first wins
  }
  return out;
}

std::string GameDir::find(const std::string& name) const {
  const auto it = by_lower_.find(lower(name));
  return it == by_lower_.end() ? std::string{} : (fs::path(folder_) / it->second).string();
}

std::vector<std::string> GameDir::with_extension(const std::string& ext) const {
  const std::string want = lower(ext);
  std::vector<std::string> out;
  for (const auto& [low, name] : by_lower_)  // a map: already in lower-case name order
    if (low.size() >= want.size() && low.compare(low.size() - want.size(), want.size(), want) == 0)
      out.push_back((fs::path(folder_) / name).string());
  return out;
}

core::Result<std::string> GameDir::require(const std::string& name, const std::string& what) const {
  std::string p = find(name);
  if (p.empty())
    return core::make_error(core::ErrorKind::not_found, folder_,
                            (what.empty() ? "" : what + ": ") + "file " + name + " not found");
  return p;
}

core::Result<std::vector<uint8_t>> GameDir::read(const std::string& name, const std::string& what) const {
  CVRSPLAT_TRY(p, require(name, what));
  auto bytes = core::read_file_bytes(p);
  if (!bytes && !what.empty()) bytes.error().message = what + ": " + bytes.error().message;
  return bytes;
}

}  // namespace cvrsplat::units
