// cvrsplat::units — a game installation folder with case-insensitive names.
//
// A Windows install copied to Linux keeps names like "VBp.cvr" that the game
// asks for as "VBP.CVR". GameDir lists the folder once (not recursively) and
// resolves names ignoring ASCII case; when two entries differ only by case
// the lexicographically first wins, so the choice never depends on directory
// order. Missing folders and files are Error values naming the folder and the
// file asked for; nothing throws. Cost: one directory listing, then O(log n)
// per lookup.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/result.h"

namespace cvrsplat::units {

class GameDir {
 public:
  static core::Result<GameDir> open(const std::string& folder);

  const std::string& folder() const { return folder_; }
  // Full path of NAME in the folder, or empty when absent.
  std::string find(const std::string& name) const;
  // Full path, or an Error "<folder>: <what>: file <name> not found".
  core::Result<std::string> require(const std::string& name, const std::string& what = {}) const;
  // Full paths of the entries whose name ends in EXT in any case (".cvr"),
  // sorted by lower-case name.
  std::vector<std::string> with_extension(const std::string& ext) const;
  // The whole file, or an Error naming it.
  core::Result<std::vector<uint8_t>> read(const std::string& name, const std::string& what = {}) const;

 private:
  std::string folder_;
  std::map<std::string, std::string> by_lower_;  // lower-case name -> name on disk
};

}  // namespace cvrsplat::units
