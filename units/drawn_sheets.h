// cvrsplat::units — sheets already drawn in a run, for designs that draw the
// same pixels.
//
// Designs that differ only in what a sheet does not draw (the Probability
// Sheath is No Armour plus an overlay pass that sheets leave out) give the
// same scene: the same models, animation models, offsets, frames, colour
// tables and palette, part for part, at the same scale and frame range. Such
// a sheet's pixels and layout are the same bytes, so a design whose key
// (key(): those inputs as raw bits and addresses) was drawn earlier in the
// run takes that sheet's layout and encoded PNGs and writes them under its own
// name; its JSONs are written for its name as always. Addresses are sound
// keys because the models and colour tables live for the whole run
// (units::ModelCache, UnitData). Every other input of a sheet (the view and
// sheet options) is the run's and must be the same for every job sharing a
// DrawnSheets.
//
// Bounded: at most kKeep sheets of at most kMaxBytes in all are kept, the
// oldest dropped first; a design whose sheet was dropped or is still being
// drawn by another job draws its own (never waits), so which designs copy
// can depend on timing but no byte of output does. Thread-safe.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "render/view.h"
#include "sheet/sheet.h"
#include "sheet/sheet_meta.h"

namespace cvrsplat::units {

class DrawnSheets {
 public:
  using Key = std::vector<uint64_t>;
  // The inputs of SCENE's sheet under SPEC that differ between designs.
  static Key key(const render::Scene& scene, const sheet::SheetSpec& spec);

  struct Drawn {
    sheet::Sheet layout;  // cells, sizes, facings, frames; no pixels
    sheet::EncodedSheet encoded;
  };
  // The sheet drawn for KEY, or null.
  std::shared_ptr<const Drawn> find(const Key& key) const;
  // SHEET's layout (not its pixels) and ENCODED, kept under KEY unless they
  // are over kMaxBytes or another job kept KEY first; returned either way.
  std::shared_ptr<const Drawn> keep(const Key& key, const sheet::Sheet& sheet, sheet::EncodedSheet encoded);

  static constexpr size_t kKeep = 64;
  static constexpr size_t kMaxBytes = size_t(64) << 20;

 private:
  mutable std::mutex mu_;
  std::deque<std::pair<Key, std::shared_ptr<const Drawn>>> kept_;  // oldest first
  size_t bytes_ = 0;
};

}  // namespace cvrsplat::units
