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
  auto bytes = dir.read(name);
  if (!bytes) return bytes.error();
  return std::string(bytes->begin(), bytes->end());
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
  auto dir = units::GameDir::open(folder);
  if (!dir) return dir.error();
  UnitData d{std::move(dir.value()), {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};

  auto alpha_text = read_text(d.dir, "alpha.txt");
  if (!alpha_text) return alpha_text.error();
  auto alpha = units::parse_alpha_txt(alpha_text.value(), d.dir.find("alpha.txt"));
  if (!alpha) return alpha.error();
  d.components.alpha = std::move(alpha.value());

  auto pcx_bytes = d.dir.read("palette.pcx", "the game palette");
  if (!pcx_bytes) return pcx_bytes.error();
  auto pcx = units::read_pcx_palette(pcx_bytes.value(), d.dir.find("palette.pcx"));
  if (!pcx) return pcx.error();
  d.palette = game_palette(pcx.value());

  if (d.dir.find("system.txt").empty()) {
    d.keys = exe_default_colour_keys();
    d.warnings.push_back(folder + ": system.txt not found; using the exe's default colours, which do not match "
                                  "the shipped game (engine-units §2.1)");
  } else {
    d.system_txt = d.dir.find("system.txt");
    auto sys_text = read_text(d.dir, "system.txt");
    if (!sys_text) return sys_text.error();
    auto sys = units::parse_system_txt(sys_text.value(), d.system_txt);
    if (!sys) return sys.error();
    d.keys = colour_keys(sys.value());
    d.slot_names = sys->slot_names;
    d.light_dir = sys->light_dir;
  }

  auto vbp_path = d.dir.require("VBP.cvr", "the faction colour template");
  if (!vbp_path) return vbp_path.error();
  auto vbp = core::load_cvr(vbp_path.value());
  if (!vbp) return vbp.error();
  // The faction and armour tables are tints of VBP's shade table: without its
  // PALETTE_DATA they would all be black, so no unit colour could be right.
  if (!vbp->has_palette)
    return core::Error{vbp_path.value(), {}, 0,
                       "the faction colour template has no PALETTE_DATA (its shade table makes every "
                       "faction and armour colour)"};
  d.colours = unit_colours(vbp.value(), d.palette, d.keys);

  for (PartOffset o : kAnimOffsets) {
    const std::string file = offset_source_file(o);
    const std::string path = d.dir.find(file);
    if (path.empty()) {
      d.missing_anim_files.push_back(file);
      continue;
    }
    auto m = core::load_cvr(path);
    if (!m) return m.error();
    const core::Vec3f delta = anim_delta(m.value());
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
  auto path = dir.require(file);
  if (!path) return path.error();
  auto m = render::timed(render::Stage::decode, [&] { return core::load_cvr(path.value()); });  // outside the lock
  if (!m) return m.error();
  std::lock_guard<std::mutex> lock(mu_);
  auto [it, inserted] = models_.emplace(key, std::make_shared<const core::Model>(std::move(m.value())));
  return it->second;
}

core::Result<std::string> ModelCache::sha256(const std::string& path) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = hashes_.find(path); it != hashes_.end()) return it->second;
  }
  auto h = io::sha256_file(path);
  if (!h) return h.error();
  std::lock_guard<std::mutex> lock(mu_);
  return hashes_.emplace(path, h.value()).first->second;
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
    return core::Error{data.dir.folder(), {}, 0, "unit " + unit.name + ": missing " + list};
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
