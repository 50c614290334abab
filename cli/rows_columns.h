// A sheet's rows and columns as the CLI spells them, shared by sheet, unit
// and units: --facings all|0,2,4 and --frames all|N|A-B.
#pragma once

#include <string>
#include <vector>

namespace cvrsplat::cli {

// "all" (0..7) or a comma list of single digits 0..7; false on anything else.
bool parse_facings(const std::string& s, std::vector<int>& out);

// "all" (first 0, last −1: the scene's last), "N", or "A-B" with 0 <= A <= B.
bool parse_frames(const std::string& s, int& first, int& last);

}  // namespace cvrsplat::cli
