// cvrsplat: one CLI, one subcommand per file (cli/cmd_*.cpp).
#include <cstdio>
#include <vector>

#include "cli/commands.h"
#include "cli/console.h"

int main(int argc, char** argv) {
  using namespace cvrsplat::cli;
  CLI::App root{"cvrsplat — CPU splat renderer for Alpha Centauri Caviar (.cvr) voxel models"};
  root.set_version_flag("--version", CVRSPLAT_VERSION);
  root.formatter(words_formatter());
  root.require_subcommand(1);
  std::vector<Command> commands = {
      add_info(root),
      add_render(root),
      add_sheet(root),
      add_dump(root),
      add_diff(root),
      add_unit(root),
      add_units(root),
      add_convert(root),
      add_gallery(root),
      add_help(root),
  };
  for (auto& c : commands) {
    c.app->set_version_flag("--version", CVRSPLAT_VERSION);
    add_quiet_flag(*c.app);
  }
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = root.exit(e);
    return code == 0 ? 0 : 2;  // usage errors exit 2
  }
  for (auto& c : commands)
    if (c.app->parsed()) return finish_stdout(c.app->get_name(), c.run());
  return 2;
}
