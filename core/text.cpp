#include "core/text.h"

#include <cstdint>
#include <cstdio>

namespace cvrsplat::core {
namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD

// The length of the valid UTF-8 sequence at S[I], or 0 with SKIP set to the
// bytes of its maximal invalid subpart (at least 1). The ranges of the second
// byte exclude overlong forms, surrogates and code points above U+10FFFF
// (Unicode §3.9, table 3-7).
size_t sequence(std::string_view s, size_t i, size_t& skip) {
  const uint8_t b = uint8_t(s[i]);
  skip = 1;
  if (b < 0x80) return 1;
  size_t n = 0;
  uint8_t lo = 0x80, hi = 0xBF;
  if (b >= 0xC2 && b <= 0xDF) n = 2;
  else if (b >= 0xE0 && b <= 0xEF) {
    n = 3;
    if (b == 0xE0) lo = 0xA0;
    if (b == 0xED) hi = 0x9F;
  } else if (b >= 0xF0 && b <= 0xF4) {
    n = 4;
    if (b == 0xF0) lo = 0x90;
    if (b == 0xF4) hi = 0x8F;
  } else {
    return 0;  // a continuation byte, C0, C1 or F5..FF: never a lead
  }
  for (size_t k = 1; k < n; ++k) {
    if (i + k >= s.size()) return 0;
    const uint8_t c = uint8_t(s[i + k]);
    if (c < lo || c > hi) return 0;
    skip = k + 1;
    lo = 0x80;
    hi = 0xBF;
  }
  return n;
}

template <class Emit>
void each_sequence(std::string_view s, Emit&& emit) {
  for (size_t i = 0; i < s.size();) {
    size_t skip = 0;
    const size_t n = sequence(s, i, skip);
    emit(n ? s.substr(i, n) : kReplacement);
    i += n ? n : skip;
  }
}

}  // namespace

std::string valid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  each_sequence(s, [&](std::string_view seq) { out += seq; });
  return out;
}

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  each_sequence(s, [&](std::string_view seq) {
    const uint8_t c = uint8_t(seq[0]);
    // C1 controls (U+0080..U+009F) are the two bytes C2 80..C2 9F.
    const bool c1 = seq.size() == 2 && c == 0xC2 && uint8_t(seq[1]) <= 0x9F;
    if (seq.size() == 1 && c == '\n') out += "\\n";
    else if (seq.size() == 1 && c == '\t') out += "\\t";
    else if (seq.size() == 1 && c == '\r') out += "\\r";
    else if ((seq.size() == 1 && (c < 0x20 || c == 0x7F)) || c1) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c1 ? unsigned(uint8_t(seq[1])) : unsigned(c));
      out += buf;
    } else {
      out += seq;
    }
  });
  return out;
}

}  // namespace cvrsplat::core
