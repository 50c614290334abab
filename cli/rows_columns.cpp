#include "cli/rows_columns.h"

#include <algorithm>
#include <cstdio>

namespace cvrsplat::cli {

bool parse_facings(const std::string& s, std::vector<int>& out) {
  out.clear();
  if (s == "all") {
    for (int k = 0; k < 8; ++k) out.push_back(k);
    return true;
  }
  size_t pos = 0;
  while (pos <= s.size()) {
    const size_t comma = std::min(s.find(',', pos), s.size());
    const std::string item = s.substr(pos, comma - pos);
    if (item.size() != 1 || item[0] < '0' || item[0] > '7') return false;
    // A facing twice would draw a row the JSON cannot name apart from the
    // first (frame names are NAME_fK_FRAME).
    if (std::find(out.begin(), out.end(), item[0] - '0') != out.end()) return false;
    out.push_back(item[0] - '0');
    pos = comma + 1;
  }
  return !out.empty();
}

bool parse_frames(const std::string& s, int& first, int& last) {
  if (s == "all") {
    first = 0;
    last = -1;
    return true;
  }
  int a = 0, b = 0;
  char dash = 0, extra = 0;
  const int n = std::sscanf(s.c_str(), "%d%c%d%c", &a, &dash, &b, &extra);
  if (n == 1 && a >= 0) {
    first = last = a;
    return true;
  }
  if (n == 3 && dash == '-' && a >= 0 && b >= a) {
    first = a;
    last = b;
    return true;
  }
  return false;
}

}  // namespace cvrsplat::cli
