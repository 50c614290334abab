// cvrsplat::core — text from untrusted bytes made safe to show.
//
// Object names, chunk strings, file names and error messages come from
// files and paths, and may hold any bytes (a Latin-1 file name, a name
// chunk of binary). Everything that reaches JSON or a terminal goes through
// here: valid_utf8 replaces every invalid sequence with U+FFFD, one per
// maximal invalid subpart (Unicode 15 §3.9, "U+FFFD substitution of maximal
// subparts"), the rule nlohmann::json's error_handler_t::replace applies
// (io/json_text.h), so a name reads the same in JSON and on the terminal.
// printable also escapes control characters (C0, DEL and C1) as \n, \t,
// \r or \xNN, so a name cannot move the cursor or end a line. Nothing here
// throws except std::bad_alloc.
#pragma once

#include <string>
#include <string_view>

namespace cvrsplat::core {

// S with every invalid UTF-8 sequence replaced by U+FFFD.
std::string valid_utf8(std::string_view s);

// valid_utf8(S) with control characters escaped (a backslash stays itself).
std::string printable(std::string_view s);

}  // namespace cvrsplat::core
