#include "units/unit_sheet_job.h"

#include <span>

#include "io/sha256.h"
#include "render/stage_stats.h"
#include "units/unit_json.h"
#include "units/unit_scene.h"

namespace cvrsplat::units {
namespace {

class UnitSheetJob final : public sheet::BatchJob {
 public:
  UnitSheetJob(const UnitData& d, std::shared_ptr<ModelCache> c, const UnitSpec& s, const sheet::SheetJobOptions& o,
               bool animate)
      : data_(d), cache_(std::move(c)), spec_(s), opt_(o), animate_(animate) {
    label_ = unit_name(d.components, s);
  }

  std::string label() const override { return label_; }

  core::Result<int> open() override {
    CVRSPLAT_TRY(u, build_unit(data_.components, spec_, data_.offsets));
    unit_ = std::move(u);
    CVRSPLAT_TRY(sc, unit_scene(data_, unit_, *cache_, animate_));
    scene_ = std::make_unique<UnitScene>(std::move(sc));
    sheet_spec_ = opt_.spec;
    sheet_spec_.view.scale_num = unit_.scale_num;  // engine-units §2.4–2.5
    sheet_spec_.view.scale_den = unit_.scale_den;
    sheet_spec_.prepare_cache = &cache_->prepared();  // the designs share parts, poses and facings
    if (animate_ && sheet_spec_.last_frame < 0) sheet_spec_.first_frame = 0, sheet_spec_.last_frame = scene_->counter_frames - 1;
    meta_.name = unit_.name;
    meta_.format = opt_.format;
    for (size_t i = 0; i < scene_->parts.size(); ++i) {
      const std::string path = data_.dir.find(scene_->parts[i].part.file);
      CVRSPLAT_TRY(hash, cache_->sha256(path));
      meta_.sources.push_back(sheet::SheetSource{"part " + std::to_string(i), path, std::move(hash)});
    }
    // A design whose scene an earlier design drew takes that sheet (drawn_sheets.h); its
    // views are still steps, each a copy (the summary counts every design's views).
    key_ = DrawnSheets::key(scene_->scene, sheet_spec_);
    if ((drawn_ = cache_->drawn().find(key_))) return int(drawn_->layout.cells.size());
    CVRSPLAT_TRY(builder, sheet::SheetBuilder::make(scene_->scene, sheet_spec_));
    builder_ = std::move(builder);
    return builder_->views();
  }

  core::Status step(int i) override {
    if (!drawn_) return builder_->render(i);
    render::count_views(0, 1);
    return core::Ok{};
  }

  core::Result<std::vector<std::string>> close() override {
    if (!drawn_) {
      CVRSPLAT_TRY(sheet, builder_->finish());
      CVRSPLAT_TRY(encoded, sheet::encode_sheet(sheet, sheet_spec_, meta_.name, opt_.out_dir, opt_.png_level));
      drawn_ = cache_->drawn().keep(key_, sheet, std::move(encoded));  // the PNGs moved, not copied
    }
    // NAME.unit.json names the sheet's images and is committed with them (one AtomicGroup): a
    // failure leaves the unit's earlier files, never a new sheet beside an old unit.json.
    std::vector<std::string> images;
    for (const std::string& f : sheet::sheet_file_names(sheet_spec_, meta_.name))
      if (f.ends_with(".png")) images.push_back(f);
    const sheet::ExtraFile unit_file{unit_.name + ".unit.json",
                                     unit_json(data_.components, unit_,
                                               data_.slot_names[static_cast<size_t>(unit_.spec.faction)], images)};
    CVRSPLAT_TRY(written, sheet::write_encoded_sheet_files(drawn_->layout, sheet_spec_, meta_, drawn_->encoded,
                                                           opt_.out_dir, std::span(&unit_file, 1)));
    builder_.reset();
    scene_.reset();
    drawn_.reset();
    return written;
  }

 private:
  const UnitData& data_;
  std::shared_ptr<ModelCache> cache_;
  UnitSpec spec_;
  sheet::SheetJobOptions opt_;
  bool animate_;
  std::string label_;
  Unit unit_;
  std::unique_ptr<UnitScene> scene_;
  sheet::SheetSpec sheet_spec_;
  sheet::SheetMeta meta_;
  std::unique_ptr<sheet::SheetBuilder> builder_;
  DrawnSheets::Key key_;
  std::shared_ptr<const DrawnSheets::Drawn> drawn_;  // taken from an earlier design, or drawn here
};

}  // namespace

std::unique_ptr<sheet::BatchJob> make_unit_sheet_job(const UnitData& data, std::shared_ptr<ModelCache> cache,
                                              const UnitSpec& spec, const sheet::SheetJobOptions& options,
                                              bool animate) {
  return std::make_unique<UnitSheetJob>(data, std::move(cache), spec, options, animate);
}

}  // namespace cvrsplat::units
