// Benchmark helpers: where the real game files are (env CVRSPLAT_SMAC, else
// ../shared/testdata/smac relative to the source tree).
#pragma once

#include <string>
#include <vector>

namespace cvrsplat::bench {

std::string smac_dir();
// All .cvr files of smac_dir(), sorted; empty when the folder is absent.
std::vector<std::string> real_files();
// A real file by name, ignoring case; empty if absent.
std::string real_file(const std::string& name);

}  // namespace cvrsplat::bench
