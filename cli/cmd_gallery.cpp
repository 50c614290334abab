// `cvrsplat gallery OUTDIR`: OUTDIR/index.html showing every sheet in the
// folder (sheet/gallery.h, docs/sheets.md#the-gallery); `--html` on sheet,
// unit and units runs the same after writing their sheets.
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/console.h"
#include "sheet/gallery.h"

namespace cvrsplat::cli {

int write_gallery_page(const char* cmd, const std::string& dir, bool recursive) {
  auto g = sheet::write_gallery(dir, recursive);
  if (!g) {
    std::fprintf(stderr, "%s: gallery: %s\n", cmd, g.error().to_string().c_str());
    return 1;
  }
  for (const std::string& s : g->skipped) note("%s: gallery: skipped %s\n", cmd, s.c_str());
  note("%s: gallery of %d sheets: %s/index.html\n", cmd, g->sheets, dir.c_str());
  return 0;
}

Command add_gallery(CLI::App& root) {
  auto dir = std::make_shared<std::string>();
  auto recursive = std::make_shared<bool>(false);
  CLI::App* app = root.add_subcommand(
      "gallery", "OUTDIR/index.html: every sheet in OUTDIR animated, with a filter; opens from file://");
  app->add_option("OUTDIR", *dir, "a folder written by sheet, unit or units")->required();
  app->add_flag("-r,--recursive", *recursive,
                "also the sheets in the folders below OUTDIR (16 levels, symbolic links to folders not followed)");
  return Command{app, [dir, recursive] { return write_gallery_page("gallery", *dir, *recursive); }};
}

}  // namespace cvrsplat::cli
