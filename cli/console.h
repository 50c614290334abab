// What the subcommands print besides their results, and the "-" rules.
//
// --quiet (-q), on every subcommand (added in main.cpp): no progress bar, no
// notes, no warnings and no "wrote ..." summaries, on stderr or stdout; what
// a command exists to print (info, dump, diff's report, units --list, the
// --progress JSON lines and --stats that were asked for) and every error
// still print, and the exit code is unchanged. Warnings go too, as with
// TexturePacker's and Aseprite's --quiet: a script that wants them leaves
// -q out (docs/render.md, "Standard input and output").
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace cvrsplat::cli {

void add_quiet_flag(CLI::App& app);
bool quiet();

// printf to stderr unless --quiet: notes, warnings, progress.
void note(const char* format, ...) __attribute__((format(printf, 1, 2)));
// printf to stdout unless --quiet: a command's summary of what it wrote.
void summary(const char* format, ...) __attribute__((format(printf, 1, 2)));

// `-o -` for a command that writes a folder of files (sheet, unit, units: a
// PNG always comes with its JSON): false after "CMD: ..." on stderr, the
// usage error (exit 2); only `render -o -` writes one image to stdout.
bool folder_output_ok(const char* cmd, const std::string& out);

// After a command ran: flushes stdout and, if any write to it failed (a full
// disk, a closed pipe with SIGPIPE ignored), says "cvrsplat CMD: <stdout>:
// write: REASON" on stderr and returns 1 in place of a 0; other codes pass.
// info, dump, diff's report and units --list print through stdio, whose errors
// show only here.
int finish_stdout(const std::string& cmd, int code);

}  // namespace cvrsplat::cli
