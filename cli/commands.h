// The cvrsplat subcommands. Each cmd_*.cpp registers one subcommand on the
// app and runs it; exit codes: 0 ok, 1 an input failed, 2 usage error.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

namespace cvrsplat::cli {

// A registered subcommand: `run` is called when it was selected and returns
// the process exit code.
using Runner = std::function<int()>;
struct Command {
  CLI::App* app;
  Runner run;
};

Command add_info(CLI::App& root);
Command add_render(CLI::App& root);
Command add_sheet(CLI::App& root);
Command add_dump(CLI::App& root);
Command add_diff(CLI::App& root);
Command add_unit(CLI::App& root);
Command add_units(CLI::App& root);
Command add_convert(CLI::App& root);
Command add_gallery(CLI::App& root);
Command add_help(CLI::App& root);  // last: it lists the others

// Help that shows an option's choices as words (cli/help.cpp); set on the
// root before the subcommands are added, which inherit it.
std::shared_ptr<CLI::Formatter> words_formatter();

// Writes DIR/index.html (the gallery) and reports on stderr as CMD; the exit code.
int write_gallery_page(const char* cmd, const std::string& dir, bool recursive = false);

}  // namespace cvrsplat::cli
