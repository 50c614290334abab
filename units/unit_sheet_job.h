// cvrsplat::units — one unit's sprite sheet as a batch job (sheet/batch.h).
//
// open() builds the unit (unit_builder.h), resolves its parts through the
// shared ModelCache and starts a SheetBuilder over its scene with the unit's
// scale tweak; the steps are the sheet's views; close() writes the sheet's
// files (sheet/sheet_meta.h: meta.cvrsplat.sources lists the parts in add
// order with their SHA-256) and NAME.unit.json (unit_json.h: the parts with
// variants, tables, offsets and frames). A unit whose files are missing
// fails at open() naming them; the others go on. With `animate` the columns
// are counters 0..counter_frames-1 (unit_scene.h) unless the spec gives a
// frame range. The Probability Sheath overlay is not drawn into sheets
// (the sheet has no destination-remap pass); NAME.unit.json still lists it.
// UnitData must outlive the job; the cache is shared by all jobs.
#pragma once

#include <memory>

#include "sheet/batch.h"
#include "sheet/sheet_job.h"
#include "units/unit_assets.h"
#include "units/unit_builder.h"

namespace cvrsplat::units {

std::unique_ptr<sheet::BatchJob> make_unit_sheet_job(const UnitData& data, std::shared_ptr<ModelCache> cache,
                                              const UnitSpec& spec, const sheet::SheetJobOptions& options,
                                              bool animate);

}  // namespace cvrsplat::units
