// cvrsplat-diff: `cvrsplat diff` for any image format OpenImageIO reads
// (EXR, TIFF, JPEG, ...; PNGs through libpng as in cvrsplat). A separate
// executable so that only this path loads OpenImageIO; `cvrsplat diff` runs
// it when an input is not a PNG (cli/cmd_diff.cpp). Same options, report
// and exit codes (cli/diff_run.h).
#include <cstdio>

#include "cli/diff_run.h"
#include "io/image_read_oiio.h"

int main(int argc, char** argv) {
  using namespace cvrsplat;
  CLI::App app{"cvrsplat-diff — compare two images of any format OpenImageIO reads, like idiff"};
  app.set_version_flag("--version", CVRSPLAT_VERSION);
  cli::DiffArgs args;
  cli::add_diff_options(app, args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;  // usage errors exit 2
  }
  return cli::run_diff(args, io::read_image_rgba8, "cvrsplat diff");
}
