#include "units/unit_assets.h"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "core/cvr_read.h"
#include "units/game_text.h"
#include "units/pcx.h"
#include "io/sha256.h"
#include "render/light.h"
#include "render/stage_stats.h"

namespace cvrsplat::units {
namespace {

core::Result<std::string> read_text(const units::GameDir& dir, const std::string& name) {
  CVRSPLAT_TRY(bytes, dir.read(name));
  return std::string(bytes.begin(), bytes.end());
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool needs_offset(const Unit& u, PartOffset o) {
  const auto uses = [o](const std::vector<UnitPart>& ps) {
    return std::any_of(ps.begin(), ps.end(), [o](const UnitPart& p) { return p.offset_from == o; });
  };
  return uses(u.parts) || uses(u.overlay);
}

constexpr PartOffset kAnimOffsets[] = {PartOffset::kGun, PartOffset::kDrop, PartOffset::kHtGun, PartOffset::kHtLights};

}  // namespace

const char* offset_source_file(PartOffset o) {
  switch (o) {  // engine-details §5.1
    case PartOffset::kGun: return "AVGMTGUN.cvr";
    case PartOffset::kDrop: return "ADROPER.cvr";
    case PartOffset::kHtGun: return "AVHT-GunReposition.cvr";
    case PartOffset::kHtLights: return "AVHT-LightsReposition.cvr";
    case PartOffset::kNone:
    case PartOffset::kInfantry: break;
  }
  return "";
}

core::Result<UnitData> load_unit_data(const std::string& folder) {
  CVRSPLAT_TRY(dir, units::GameDir::open(folder));
  UnitData d{std::move(dir), {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};

  CVRSPLAT_TRY(alpha_text, read_text(d.dir, "alpha.txt"));
  CVRSPLAT_TRY(alpha, units::parse_alpha_txt(alpha_text, d.dir.find("alpha.txt")));
  d.components.alpha = std::move(alpha);

  CVRSPLAT_TRY(pcx_bytes, d.dir.read("palette.pcx", "the game palette"));
  CVRSPLAT_TRY(pcx, units::read_pcx_palette(pcx_bytes, d.dir.find("palette.pcx")));
  d.palette = game_palette(pcx);

  if (d.dir.find("system.txt").empty()) {
    d.keys = exe_default_colour_keys();
    d.warnings.push_back(folder + ": system.txt not found; using the exe's default colours, which do not match "
                                  "the shipped game (engine-units §2.1)");
  } else {
    d.system_txt = d.dir.find("system.txt");
    CVRSPLAT_TRY(sys_text, read_text(d.dir, "system.txt"));
    CVRSPLAT_TRY(sys, units::parse_system_txt(sys_text, d.system_txt));
    d.keys = colour_keys(sys);
    d.slot_names = sys.slot_names;
    d.light_dir = sys.light_dir;
  }

  CVRSPLAT_TRY(vbp_path, d.dir.require("VBP.cvr", "the faction colour template"));
  CVRSPLAT_TRY(vbp, core::load_cvr(vbp_path));
  // The faction and armour tables are tints of VBP's shade table: without its
  // PALETTE_DATA they would all be black, so no unit colour could be right.
  if (!vbp.has_palette)
    return core::make_error(core::ErrorKind::not_found, vbp_path,
                            "the faction colour template has no PALETTE_DATA (its shade table makes every "
                            "faction and armour colour)");
  d.colours = unit_colours(vbp, d.palette, d.keys);

  for (PartOffset o : kAnimOffsets) {
    const std::string file = offset_source_file(o);
    const std::string path = d.dir.find(file);
    if (path.empty()) {
      d.missing_anim_files.push_back(file);
      continue;
    }
    CVRSPLAT_TRY(m, core::load_cvr(path));
    const core::Vec3f delta = anim_delta(m);
    (o == PartOffset::kGun ? d.offsets.gun : o == PartOffset::kDrop ? d.offsets.drop
                           : o == PartOffset::kHtGun                ? d.offsets.ht_gun
                                                                    : d.offsets.ht_lights) = delta;
  }
  return d;
}

core::Result<core::Vec3f> system_light(const UnitData& data, std::string& note) {
  note.clear();
  if (!data.light_dir) {
    note = (data.system_txt.empty() ? std::string("no system.txt") : data.system_txt + " has no #VEH_LIGHT_DIR_MAP") +
           ": the exe's built-in light (-1, 1, 1)/sqrt 3, as the game";
    return render::kBuiltinLight;
  }
  const auto& v = data.light_dir->xyz;
  if (auto l = render::light_vector(v[0], v[1], v[2])) return *l;
  return core::make_error(core::ErrorKind::format, data.system_txt,
                          "#VEH_LIGHT_DIR_MAP line " + std::to_string(data.light_dir->line), data.light_dir->offset,
                          "the light vector is 0, 0, 0 (the game would shade with NaN)");
}

core::Result<std::shared_ptr<const core::Model>> ModelCache::get(const units::GameDir& dir, const std::string& file) {
  const std::string key = lower(file);
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = models_.find(key); it != models_.end()) return it->second;
  }
  CVRSPLAT_TRY(path, dir.require(file));
  CVRSPLAT_TRY(
      m, render::timed(render::Stage::decode, [&] { return core::load_cvr(path); }));  // outside the lock
  std::lock_guard<std::mutex> lock(mu_);
  auto [it, inserted] = models_.emplace(key, std::make_shared<const core::Model>(std::move(m)));
  return it->second;
}

core::Result<std::string> ModelCache::sha256(const std::string& path) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = hashes_.find(path); it != hashes_.end()) return it->second;
  }
  CVRSPLAT_TRY(h, io::sha256_file(path));
  std::lock_guard<std::mutex> lock(mu_);
  return hashes_.emplace(path, std::move(h)).first->second;
}

std::vector<std::string> missing_files(const UnitData& data, const Unit& unit) {
  std::vector<std::string> out;
  const auto note = [&out](const std::string& f) {
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  };
  for (const auto* ps : {&unit.parts, &unit.overlay})
    for (const auto& p : *ps)
      if (data.dir.find(p.file).empty()) note(p.file);
  for (PartOffset o : kAnimOffsets) {
    const std::string f = offset_source_file(o);
    if (needs_offset(unit, o) &&
        std::find(data.missing_anim_files.begin(), data.missing_anim_files.end(), f) != data.missing_anim_files.end())
      note(f);
  }
  return out;
}

core::Result<std::vector<ResolvedPart>> resolve_parts(const UnitData& data, const Unit& unit,
                                                      const std::vector<UnitPart>& parts, ModelCache& cache) {
  const std::vector<std::string> missing = missing_files(data, unit);
  if (!missing.empty()) {
    std::string list;
    for (const auto& f : missing) list += (list.empty() ? "" : ", ") + f;
    return core::make_error(core::ErrorKind::not_found, data.dir.folder(),
                            "unit " + unit.name + ": missing " + list);
  }
  std::vector<ResolvedPart> out;
  for (const auto& p : parts) {
    auto m = cache.get(data.dir, p.file);
    if (!m) {
      m.error().message = "unit " + unit.name + ": " + m.error().message;
      return m.error();
    }
    ResolvedPart r{p, m.value(), 0, nullptr};
    // engine-details §3.2: frame % frameCount, with FRAME_COUNTER at its uint32 width.
    const int64_t frames = r.model->frames;
    r.frame = frames > 0 ? static_cast<int>(p.frame % frames) : 0;
    switch (p.table) {
      case PartTable::kOwn: break;
      case PartTable::kFaction: r.table = &data.colours.faction[static_cast<size_t>(unit.spec.faction)]; break;
      case PartTable::kArmour: r.table = &data.colours.armour[static_cast<size_t>(p.tint)]; break;
      case PartTable::kLevel: r.table = &data.colours.level; break;
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace cvrsplat::units
