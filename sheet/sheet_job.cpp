#include "sheet/sheet_job.h"

#include <filesystem>

#include "core/cvr_read.h"
#include "io/sha256.h"
#include "io/atomic_file.h"
#include "render/stage_stats.h"
#include "render/scene_warnings.h"

namespace cvrsplat::sheet {
namespace {

namespace fs = std::filesystem;

class SheetJob final : public SheetBuilderJob {
 public:
  SheetJob(SheetInput in, const SheetJobOptions& o, std::string refuse)
      : in_(std::move(in)), opt_(o), refuse_(std::move(refuse)) {}

  std::string label() const override { return in_.label; }
  std::vector<std::string> warnings() const override { return warnings_; }

  core::Result<int> open() override {
    if (!refuse_.empty()) return core::make_error(core::ErrorKind::usage, refuse_);
    meta_.name = in_.name;
    meta_.format = opt_.format;
    meta_.recipe = in_.recipe;
    // Inputs are never overwritten: no output may name a part, its
    // animation or the recipe.
    std::vector<std::string> inputs;
    if (!in_.recipe.empty()) inputs.push_back(in_.recipe);
    for (const PartInput& p : in_.parts) {
      inputs.push_back(p.file);
      if (!p.anim.empty()) inputs.push_back(p.anim);
    }
    for (const std::string& out : sheet_file_names(opt_.spec, in_.name))
      for (const std::string& input : inputs)
        CVRSPLAT_RETURN_IF_ERROR(io::check_not_input((fs::path(opt_.out_dir) / out).string(), input));

    const bool several = in_.parts.size() > 1 || !in_.recipe.empty();
    for (size_t i = 0; i < in_.parts.size(); ++i) {
      const PartInput& p = in_.parts[i];
      const std::string role = several ? "part " + std::to_string(i) : "model";
      CVRSPLAT_TRY(model, load(p.file, role));
      render::ScenePart part;
      part.model = model;
      if (!p.anim.empty()) {
        CVRSPLAT_TRY(anim, load(p.anim, several ? role + " anim" : "anim"));
        part.anim = anim;
      }
      part.offset = p.offset;
      part.frame = p.frame;
      scene_.parts.push_back(part);
    }
    warnings_ = scene_warnings(scene_);
    CVRSPLAT_TRY(builder, SheetBuilder::make(scene_, opt_.spec));
    builder_ = std::move(builder);
    if (builder_->views() == 0)
      return core::make_error(core::ErrorKind::usage,
                              "frames " + std::to_string(opt_.spec.first_frame) + "-" +
                                  std::to_string(opt_.spec.last_frame) + " are outside the scene's " +
                                  std::to_string(render::scene_frames(scene_)) + " frame(s)");
    return builder_->views();
  }

  core::Result<std::vector<std::string>> close() override {
    auto written = write_sheet(opt_.spec, meta_, opt_);
    scene_.parts.clear();
    models_.clear();
    return written;
  }

 private:
  core::Result<const core::Model*> load(const std::string& path, const std::string& role) {
    // Standard input ("-") can be read once: its bytes are hashed and decoded.
    std::string hash;
    auto model = render::timed(render::Stage::decode, [&]() -> core::Result<core::Model> {
      if (!core::is_stdin_path(path)) return core::load_cvr(path);
      auto bytes = core::read_file_bytes(path);
      if (!bytes) return bytes.error();
      hash = io::sha256_hex(*bytes);
      return core::read_cvr(*bytes, core::kStdinLabel);
    });
    if (!model) return model.error();
    if (hash.empty()) {
      auto h = io::sha256_file(path);
      if (!h) return h.error();
      hash = std::move(*h);
    }
    meta_.sources.push_back(SheetSource{role, core::input_label(path), hash});
    models_.push_back(std::make_unique<core::Model>(std::move(*model)));
    return models_.back().get();
  }

  SheetInput in_;
  const SheetJobOptions opt_;
  std::string refuse_;
  SheetMeta meta_;
  std::vector<std::string> warnings_;
  std::vector<std::unique_ptr<core::Model>> models_;
  render::Scene scene_;
};

}  // namespace

core::Status SheetBuilderJob::step(int i) { return builder_->render(i); }

core::Result<std::vector<std::string>> SheetBuilderJob::write_sheet(const SheetSpec& spec,
                                                                    const SheetMeta& meta,
                                                                    const SheetJobOptions& o) {
  const auto sheet = builder_->finish();
  builder_.reset();
  if (!sheet) return sheet.error();
  return write_sheet_files(*sheet, spec, meta, o.out_dir, o.png_level);
}

std::unique_ptr<BatchJob> make_sheet_job(SheetInput input, const SheetJobOptions& options,
                                         std::string refuse) {
  return std::make_unique<SheetJob>(std::move(input), options, std::move(refuse));
}

}  // namespace cvrsplat::sheet
