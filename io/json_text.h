// cvrsplat::io — JSON text that is always valid UTF-8.
//
// nlohmann::json throws type_error 316 when it dumps a string holding
// invalid UTF-8 (a Latin-1 file name, a binary object name), and an
// exception there aborted `info --json` and the batch's progress lines.
// Every JSON document the project writes is dumped here, with invalid
// sequences replaced by U+FFFD: the rule of core::valid_utf8 (core/text.h),
// which tests/test_limits.cpp checks against this. Control characters are
// escaped by JSON itself.
#pragma once

#include <string>

namespace cvrsplat::io {

template <class Json>
std::string json_text(const Json& j, int indent = -1, char indent_char = ' ') {
  return j.dump(indent, indent_char, false, Json::error_handler_t::replace);
}

}  // namespace cvrsplat::io
