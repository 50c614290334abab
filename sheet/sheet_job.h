// cvrsplat::sheet — one sheet as a batch job (sheet/batch.h).
//
// open() loads the input's parts (and animation files), hashes them for the
// metadata, refuses any output path that names one of its inputs, and
// builds the scene; its steps are the sheet's views; close() lays out,
// composes and writes the files (sheet/sheet_meta.h), then frees the
// models. The `cvrsplat sheet` command and the unit catalogue both run
// these; a job made with a non-empty `refuse` fails at open() with that
// message (e.g. two inputs that would write the same file names).
#pragma once

#include <memory>
#include <string>

#include "io/png_io.h"  // kPngFastLevel
#include "sheet/batch.h"
#include "sheet/recipe.h"
#include "sheet/sheet.h"
#include "sheet/sheet_meta.h"

namespace cvrsplat::sheet {

struct SheetJobOptions {
  SheetSpec spec;
  MetaFormat format = MetaFormat::hash;
  std::string out_dir = ".";
  int png_level = io::kPngFastLevel;  // libdeflate level (io/png_io.h)
};

// The part every sheet job shares (also the unit catalogue's): the steps
// are the builder's views; write_sheet() finishes the sheet, frees the
// builder and writes the files. Subclasses make builder_ in open().
class SheetBuilderJob : public BatchJob {
 public:
  core::Status step(int i) override;

 protected:
  core::Result<std::vector<std::string>> write_sheet(const SheetSpec& spec, const SheetMeta& meta,
                                                     const SheetJobOptions& options);
  std::unique_ptr<SheetBuilder> builder_;
};

std::unique_ptr<BatchJob> make_sheet_job(SheetInput input, const SheetJobOptions& options,
                                         std::string refuse = {});

}  // namespace cvrsplat::sheet
