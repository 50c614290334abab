// .cvr → .vox export and the way back with the sidecar: every real
// file rebuilds to the same bytes and views; edits change only what they touch.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <fstream>
#include <string>
#include <unistd.h>

#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "import/vox_import.h"
#include "import/cvr_meta.h"
#include "import/vox_export.h"
#include "import/vox_rebuild.h"
#include "render/render.h"
#include "render/screen_size.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

// Export, through the bytes and the JSON text as the CLI does, then rebuild.
struct RoundTrip {
  import::VoxExport ex;
  import::CvrMeta meta;
  import::VoxScene scene;
};
RoundTrip export_model(const core::Model& m) {
  RoundTrip rt;
  auto ex = import::export_vox(m);
  EXPECT_TRUE(ex) << ex.error().to_string();
  rt.ex = std::move(ex.value());
  auto text = import::meta_json(rt.ex.meta);
  EXPECT_TRUE(text) << text.error().to_string();
  auto meta = import::parse_meta(*text);
  EXPECT_TRUE(meta) << meta.error().to_string();
  rt.meta = std::move(meta.value());
  auto scene = import::parse_vox(rt.ex.vox);
  EXPECT_TRUE(scene) << scene.error().to_string();
  rt.scene = std::move(scene.value());
  return rt;
}

core::Model rebuild(const import::VoxScene& scene, const import::CvrMeta& meta) {
  auto m = import::rebuild_from_vox(scene, meta);
  EXPECT_TRUE(m) << m.error().to_string();
  return m ? std::move(m.value()) : core::Model{};
}

std::vector<uint8_t> bytes_of(const core::Model& m) {
  core::WriteOptions wo;
  wo.keep_chains = true;
  auto b = core::write_cvr(m, wo);
  EXPECT_TRUE(b) << b.error().to_string();
  return b ? std::move(b.value()) : std::vector<uint8_t>{};
}

bool has_geometry(const core::Model& m) {
  return std::any_of(m.objects.begin(), m.objects.end(), [](const core::Object& o) { return !o.lods.empty(); });
}

// Calls fn(spec) for every facing, every frame, zooms −8, 0 and 16 and both colour paths.
void for_each_view(const core::Model& m, const std::function<void(const render::ViewSpec&)>& fn) {
  for (render::ColourPath path : {render::ColourPath::palette, render::ColourPath::material})
    for (int zoom : {-8, 0, 16})
      for (int frame = 0; frame < int(std::max(1u, m.frames)); ++frame)
        for (int facing = 0; facing < 8; ++facing) {
          render::ViewSpec spec;
          spec.colour = path;
          spec.zoom = zoom;
          spec.frame = frame;
          spec.facing = facing;
          fn(spec);
        }
}

std::string view_name(const render::ViewSpec& s) {
  return "facing " + std::to_string(s.facing) + " frame " + std::to_string(s.frame) + " zoom " +
         std::to_string(s.zoom) + (s.colour == render::ColourPath::material ? " material" : " palette");
}

bool same_frame(const render::Frame& a, const render::Frame& b) {
  return a.index == b.index && a.coverage == b.coverage && a.depth == b.depth && a.rgba == b.rgba && a.rgb555 == b.rgb555;
}

// Pixels where two renders differ in any output.
std::vector<std::pair<int, int>> differing(const render::Frame& a, const render::Frame& b) {
  std::vector<std::pair<int, int>> out;
  for (int y = 0; y < a.index.height(); ++y)
    for (int x = 0; x < a.index.width(); ++x)
      if (a.index.at(x, y) != b.index.at(x, y) || a.coverage.at(x, y) != b.coverage.at(x, y) ||
          a.depth.at(x, y) != b.depth.at(x, y) || !(a.rgba.at(x, y) == b.rgba.at(x, y)) ||
          a.rgb555.at(x, y) != b.rgb555.at(x, y))
        out.push_back({x, y});
  return out;
}

// Every view of A equals that of B; returns how many views were compared.
int expect_same_views(const core::Model& a, const core::Model& b, const std::string& label) {
  const render::Scene sa = render::Scene::of(a), sb = render::Scene::of(b);
  int views = 0, bad = 0;
  for_each_view(a, [&](const render::ViewSpec& spec) {
    ++views;
    if (!same_frame(render::render_view(sa, spec), render::render_view(sb, spec)) && bad++ < 3)
      ADD_FAILURE() << label << ": " << view_name(spec) << " differs";
  });
  return views;
}

TEST(VoxExport, EveryRealFileRebuildsToTheSameBytesAndViews) {
  const auto files = test::sampled_cvr_files();
  if (files.empty()) GTEST_SKIP() << "no real game files in " << test::smac_dir() << " (set CVRSPLAT_SMAC)";
  int checked = 0, views = 0, tiled = 0;
  for (const auto& path : files) {
    auto bytes = core::read_file_bytes(path);
    ASSERT_TRUE(bytes) << bytes.error().to_string();
    auto unit = core::read_cvr(*bytes, path);
    ASSERT_TRUE(unit) << unit.error().to_string();
    if (!has_geometry(*unit)) {
      EXPECT_FALSE(import::export_vox(*unit)) << path << ": a file without geometry has no .vox";
      continue;
    }
    SCOPED_TRACE(path);
    RoundTrip rt = export_model(*unit);
    const core::Model rebuilt = rebuild(rt.scene, rt.meta);
    const std::vector<uint8_t> out = bytes_of(rebuilt);
    EXPECT_TRUE(out == bytes_of(*unit)) << path << ": the rebuilt unit encodes differently";
    // NEW.cvr against UNIT.cvr itself, decoded, in every view.
    auto fresh = core::read_cvr(out, path);
    ASSERT_TRUE(fresh) << fresh.error().to_string();
    views += expect_same_views(*unit, *fresh, path);
    tiled += rt.ex.models > size_t(std::count_if(unit->objects.begin(), unit->objects.end(),
                                                 [](const core::Object& o) { return !o.lods.empty(); }));
    ++checked;
  }
  std::printf("%d files with geometry rebuilt exactly, %d views compared, %d split into tiles\n", checked, views, tiled);
  EXPECT_GT(checked, 0);
}

// The committed synthetic turret: hull, turret and a shell hidden in frames 0–3, 8 frames.
core::Model turret() {
  auto m = core::load_cvr(test::source_dir() + "/golden/inputs/turret.cvr");
  EXPECT_TRUE(m) << m.error().to_string();
  return m ? std::move(m.value()) : core::Model{};
}

size_t object_named(const core::Model& m, const std::string& name) {
  for (size_t o = 0; o < m.objects.size(); ++o)
    if (m.objects[o].name == name) return o;
  ADD_FAILURE() << "no object " << name;
  return 0;
}

TEST(VoxExport, UneditedTurretRebuildsExactly) {
  const core::Model unit = turret();
  RoundTrip rt = export_model(unit);
  const core::Model rebuilt = rebuild(rt.scene, rt.meta);
  EXPECT_TRUE(bytes_of(rebuilt) == bytes_of(unit));
  EXPECT_GT(expect_same_views(unit, rebuilt, "turret"), 0);
}

TEST(VoxExport, RecolouringOneIndexChangesOnlyThatColoursPixels) {
  const core::Model unit = turret();
  const core::Voxels& hull = unit.objects[object_named(unit, "hull")].lods[0].voxels;
  const uint8_t from = hull.colour[0];
  const auto other = std::find_if(hull.colour.begin(), hull.colour.end(), [&](uint8_t c) { return c != from; });
  ASSERT_NE(other, hull.colour.end());
  const uint8_t to = *other;
  RoundTrip rt = export_model(unit);
  for (auto& vm : rt.scene.models)
    for (auto& v : vm.voxels)
      if (v[3] == from + 1) v[3] = uint8_t(to + 1);
  const core::Model rebuilt = rebuild(rt.scene, rt.meta);
  core::Model expected = unit;  // the same unit with that colour index replaced, nothing else
  for (auto& obj : expected.objects)
    for (auto& lod : obj.lods)
      for (auto& c : lod.voxels.colour) c = c == from ? to : c;
  EXPECT_TRUE(bytes_of(rebuilt) == bytes_of(expected));
  expect_same_views(expected, rebuilt, "recoloured");
  // ... and that is a visible change.
  int changed = 0;
  const render::Scene a = render::Scene::of(unit), b = render::Scene::of(rebuilt);
  for_each_view(unit, [&](const render::ViewSpec& s) { changed += !same_frame(render::render_view(a, s), render::render_view(b, s)); });
  EXPECT_GT(changed, 0);
}

TEST(VoxExport, AddingOneVoxelChangesOnlyItsFootprint) {
  const core::Model unit = turret();
  const size_t t = object_named(unit, "turret");
  RoundTrip rt = export_model(unit);
  // One voxel on top of the turret model: the model grows by a layer, and the
  // node moves by the centre's shift so the other voxels stay (as MagicaVoxel does).
  import::VoxInstance* in = nullptr;
  for (auto& i : rt.scene.instances)
    if (i.name == "turret") in = &i;
  ASSERT_NE(in, nullptr);
  import::VoxModel& vm = rt.scene.models[size_t(in->model)];
  const auto top = std::max_element(vm.voxels.begin(), vm.voxels.end(), [](const auto& a, const auto& b) { return a[2] < b[2]; });
  const std::array<uint8_t, 4> added{(*top)[0], (*top)[1], uint8_t(vm.sz), (*top)[3]};
  vm.voxels.push_back(added);
  const int shift = (vm.sz + 1) / 2 - vm.sz / 2;
  vm.sz += 1;
  for (int a = 0; a < 3; ++a) in->translation[a] += in->rotation[a * 3 + 2] * shift;
  const core::Model rebuilt = rebuild(rt.scene, rt.meta);

  // Kept positions keep their normal codes, chains and order; one voxel more.
  const core::Voxels& before = unit.objects[t].lods[0].voxels;
  const core::Voxels& after = rebuilt.objects[t].lods[0].voxels;
  ASSERT_EQ(after.size(), before.size() + 1);
  for (size_t i = 0; i < before.size(); ++i) {
    ASSERT_EQ(after.x[i], before.x[i]);
    ASSERT_EQ(after.y[i], before.y[i]);
    ASSERT_EQ(after.z[i], before.z[i]);
    ASSERT_EQ(after.normal[i], before.normal[i]);
    ASSERT_EQ(after.dir[i], before.dir[i]);
  }
  const size_t n = before.size();
  EXPECT_EQ(after.z[n], before.z[std::max_element(before.z.begin(), before.z.end()) - before.z.begin()] + 1);
  // The footprint: the new voxel drawn alone (same object, same animation).
  core::Model alone = rebuilt;
  for (size_t o = 0; o < alone.objects.size(); ++o)
    if (o != t) alone.objects[o].lods.clear();
  core::LodBlock& b = alone.objects[t].lods[0];
  auto single = core::chain_block([&] {
    core::LodBlock one;
    one.units_per_voxel = b.units_per_voxel;
    one.voxels.x = {after.x[n]}; one.voxels.y = {after.y[n]}; one.voxels.z = {after.z[n]};
    one.voxels.normal = {after.normal[n]}; one.voxels.colour = {after.colour[n]};
    return one;
  }(), true);
  ASSERT_TRUE(single);
  b = single.value();
  const render::Scene su = render::Scene::of(unit), sr = render::Scene::of(rebuilt), sa = render::Scene::of(alone);
  int changed_views = 0;
  for_each_view(unit, [&](const render::ViewSpec& s) {
    const auto diff = differing(render::render_view(su, s), render::render_view(sr, s));
    const render::Frame foot = render::render_view(sa, s);
    changed_views += !diff.empty();
    for (const auto& [x, y] : diff)
      ASSERT_TRUE(foot.coverage.at(x, y)) << view_name(s) << ": pixel (" << x << ", " << y << ") outside the footprint";
  });
  EXPECT_GT(changed_views, 0);
}

TEST(VoxExport, DeletingAnObjectsModelRemovesOnlyThatObject) {
  const core::Model unit = turret();
  RoundTrip rt = export_model(unit);
  std::erase_if(rt.scene.instances, [](const import::VoxInstance& i) { return i.name == "turret"; });
  const core::Model rebuilt = rebuild(rt.scene, rt.meta);
  core::Model expected = unit;
  expected.objects[object_named(unit, "turret")].lods.clear();  // its animation stays
  EXPECT_TRUE(bytes_of(rebuilt) == bytes_of(expected));
  expect_same_views(expected, rebuilt, "deleted");
}

TEST(VoxExport, DeletedVoxelSplitsItsChainAndKeepsTheRest) {
  const core::Model unit = turret();
  const size_t h = object_named(unit, "hull");
  RoundTrip rt = export_model(unit);
  for (auto& i : rt.scene.instances)
    if (i.name == "hull") rt.scene.models[size_t(i.model)].voxels.erase(rt.scene.models[size_t(i.model)].voxels.begin() + 5);
  const core::Model rebuilt = rebuild(rt.scene, rt.meta);
  const core::Voxels& before = unit.objects[h].lods[0].voxels;
  const core::LodBlock& after = rebuilt.objects[h].lods[0];
  EXPECT_EQ(after.voxels.size(), before.size() - 1);
  EXPECT_EQ(after.chains_drawn_by_engine(), after.chains.size());
  // Every voxel left keeps its normal and colour.
  std::map<std::array<int, 3>, std::pair<int, int>> was;
  for (size_t i = 0; i < before.size(); ++i) was[{before.x[i], before.y[i], before.z[i]}] = {before.normal[i], before.colour[i]};
  for (size_t i = 0; i < after.voxels.size(); ++i) {
    const auto it = was.find({after.voxels.x[i], after.voxels.y[i], after.voxels.z[i]});
    ASSERT_NE(it, was.end());
    EXPECT_EQ(it->second, (std::pair<int, int>{after.voxels.normal[i], after.voxels.colour[i]}));
  }
  EXPECT_TRUE(core::write_cvr(rebuilt, {true}));  // the chains walk onto their voxels
}

TEST(VoxExport, ObjectsWiderThan256AreSplitIntoTiles) {
  core::Model m = turret();
  core::LodBlock line;
  line.units_per_voxel = 2;
  for (int i = 0; i < 600; ++i) {
    line.voxels.x.push_back(int16_t(i - 300));
    line.voxels.y.push_back(int16_t(i % 3));
    line.voxels.z.push_back(int16_t(i / 200));
    line.voxels.normal.push_back(uint16_t(i % 2048));
    line.voxels.colour.push_back(uint8_t(10 + i % 5));
  }
  auto chained = core::chain_block(line, true);
  ASSERT_TRUE(chained);
  m.objects[0].lods = {chained.value()};
  RoundTrip rt = export_model(m);
  EXPECT_EQ(rt.ex.models, 3u + 2u);  // 600 wide: three tiles, plus the other two objects
  for (const auto& vm : rt.scene.models) EXPECT_LE(std::max({vm.sx, vm.sy, vm.sz}), 256);
  EXPECT_TRUE(bytes_of(rebuild(rt.scene, rt.meta)) == bytes_of(m));
}

TEST(VoxExport, Colour255ComesBackThroughTheSidecar) {
  core::Model m = turret();
  m.objects[0].lods[0].voxels.colour[0] = 255;
  m.objects[0].lods[0].voxels.colour[1] = 254;
  RoundTrip rt = export_model(m);
  EXPECT_EQ(rt.meta.objects[0].colour255.size(), 1u);
  EXPECT_TRUE(bytes_of(rebuild(rt.scene, rt.meta)) == bytes_of(m));
}

TEST(VoxExport, HiddenObjectsSitInAHiddenGroup) {
  const core::Model unit = turret();
  auto ex = import::export_vox(unit);
  ASSERT_TRUE(ex);
  const std::string vox(ex->vox.begin(), ex->vox.end());
  EXPECT_NE(vox.find("_hidden"), std::string::npos);
  EXPECT_NE(vox.find("shell"), std::string::npos);
  // The node names survive the project's reader, hidden group or not.
  auto scene = import::parse_vox(ex->vox);
  ASSERT_TRUE(scene);
  std::vector<std::string> names;
  for (const auto& i : scene->instances) names.push_back(i.name);
  EXPECT_EQ(names, (std::vector<std::string>{"hull", "turret", "shell"}));
}

TEST(VoxExport, BadSidecarsAreErrors) {
  const core::Model unit = turret();
  auto ex = import::export_vox(unit);
  ASSERT_TRUE(ex);
  auto text = import::meta_json(ex->meta);
  ASSERT_TRUE(text);
  const std::string good = *text;
  auto bad = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    auto m = import::parse_meta(t, "x.cvrmeta.json");
    EXPECT_FALSE(m) << "accepted with " << from << " -> " << to;
    return m ? std::string{} : m.error().to_string();
  };
  EXPECT_NE(bad("\"cvrsplat-cvrmeta\"", "\"other\"").find("schema"), std::string::npos);
  EXPECT_NE(bad("\"version\": 1", "\"version\": 2").find("version"), std::string::npos);
  bad("\"steps\": \"", "\"steps\": \"!");
  bad("\"entries\": ", "\"entries\": 1");
  bad("\"flags\": 8", "\"flags\": 12");
  bad("\"lod0_voxels\": [", "\"lod0_voxels\": [1,2,3,4,5,");
  bad("\"frames\": 8", "\"frames\": 9");
  bad("\"rotation\": [1,0,0", "\"rotation\": [1,1,0");
  EXPECT_FALSE(import::parse_meta(good.substr(0, good.size() / 2)));
  EXPECT_FALSE(import::parse_meta("[]"));
  // An instance under a node the sidecar does not know is refused by name.
  auto meta = import::parse_meta(good);
  ASSERT_TRUE(meta);
  auto scene = import::parse_vox(ex->vox);
  ASSERT_TRUE(scene);
  scene->instances[0].name = "stranger";
  auto m = import::rebuild_from_vox(*scene, *meta);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("stranger"), std::string::npos);
  EXPECT_EQ(m.error().kind, core::ErrorKind::not_found);
}

// Damaged sidecars (a few characters replaced) are parsed, and where they still
// parse, rebuilt and written: each step returns a value or an Error, never
// crashes (run under ASan+UBSan by the sanitizer stage).
TEST(VoxExport, DamagedSidecarsNeverCrash) {
  const core::Model unit = turret();
  RoundTrip rt = export_model(unit);
  auto text = import::meta_json(rt.meta);
  ASSERT_TRUE(text);
  std::mt19937 rng(17);
  const char alphabet[] = "0123456789-,.[]{}\":eE+ ntrufalsAZ/=";
  int parsed = 0, rebuilt = 0;
  for (int round = 0; round < 300; ++round) {
    std::string t = *text;
    for (int k = 0; k < 1 + round % 4; ++k)
      t[rng() % t.size()] = alphabet[rng() % (sizeof alphabet - 1)];
    auto meta = import::parse_meta(t);
    if (!meta) continue;
    ++parsed;
    auto m = import::rebuild_from_vox(rt.scene, *meta);
    if (!m) continue;
    ++rebuilt;
    core::WriteOptions wo;
    wo.keep_chains = true;
    (void)core::write_cvr(*m, wo);
  }
  std::printf("of 300 damaged sidecars %d parsed and %d rebuilt\n", parsed, rebuilt);
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  auto b = core::read_file_bytes(path);
  EXPECT_TRUE(b) << b.error().to_string();
  return b ? std::move(b.value()) : std::vector<uint8_t>{};
}

TEST(ConvertCli, CvrToVoxAndBack) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("cvrsplat_voxexport_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string exe = CVRSPLAT_EXE, unit = test::source_dir() + "/golden/inputs/turret.cvr";
  const std::string vox = (dir / "turret.vox").string(), meta = (dir / "turret.cvrmeta.json").string(),
                    back = (dir / "back.cvr").string();
  auto run = test::run_command(exe + " convert '" + unit + "' '" + vox + "'");
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_TRUE(fs::exists(meta)) << "the sidecar sits next to the .vox";
  run = test::run_command(exe + " convert '" + vox + "' '" + back + "' --meta '" + meta + "'");
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_TRUE(file_bytes(back) == file_bytes(unit));
  // Usage errors: import options with --meta, a .vox output of a .vox.
  EXPECT_EQ(test::run_command(exe + " convert '" + vox + "' '" + back + "' --meta '" + meta + "' --lods 2").code, 2);
  EXPECT_EQ(test::run_command(exe + " convert '" + vox + "' '" + (dir / "x.vox").string() + "'").code, 2);
  EXPECT_EQ(test::run_command(exe + " convert '" + vox + "' '" + back + "' --meta /nonexistent.json").code, 1);
  // A plain import is chassis-sized by default; --size and --like set the size; info reports it.
  run = test::run_command(exe + " convert '" + vox + "' '" + back + "'");
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("(target 45x26)"), std::string::npos) << run.out;
  const render::ScreenSize chassis = render::screen_size(core::load_cvr(back).value());
  EXPECT_TRUE(chassis.width <= 45 && chassis.height <= 26 && (chassis.width == 45 || chassis.height >= 25))
      << chassis.width << "x" << chassis.height;
  run = test::run_command(exe + " convert '" + vox + "' '" + back + "' --size 64");
  ASSERT_EQ(run.code, 0) << run.out;
  run = test::run_command(exe + " info '" + back + "'");
  const render::ScreenSize s64 = render::screen_size(core::load_cvr(back).value());
  EXPECT_NE(run.out.find("screen size at zoom 0: " + std::to_string(s64.width) + "x" + std::to_string(s64.height) + " px"),
            std::string::npos) << run.out;
  EXPECT_GE(std::max(s64.width, s64.height), 63);
  EXPECT_LE(std::max(s64.width, s64.height), 64);
  run = test::run_command(exe + " convert '" + vox + "' '" + back + "' --like '" + unit + "'");
  ASSERT_EQ(run.code, 0) << run.out;
  const render::ScreenSize like = render::screen_size(core::load_cvr(back).value());
  const render::ScreenSize want = render::screen_size(core::load_cvr(unit).value());
  EXPECT_TRUE(like.width <= want.width && like.height <= want.height &&
              (like.width >= want.width - 1 || like.height >= want.height - 1));
  EXPECT_EQ(test::run_command(exe + " convert '" + vox + "' '" + back + "' --size 64 --units-per-voxel 3").code, 2);
  fs::remove_all(dir);
}

TEST(ScreenSize, TheVbChassisIs45x26) {
  const std::string vb = test::find_ci(test::smac_dir(), "VB.cvr");
  if (vb.empty()) GTEST_SKIP() << "no VB.cvr in " << test::smac_dir() << " (set CVRSPLAT_SMAC)";
  const render::ScreenSize s = render::screen_size(core::load_cvr(vb).value());
  EXPECT_EQ(s.width, render::kChassisSize.width);
  EXPECT_EQ(s.height, render::kChassisSize.height);
}

TEST(ScreenSize, FitScaleFindsTheLargestScaleThatFits) {
  core::Model m = turret();
  const float before = m.objects[0].lods[0].units_per_voxel;
  auto got = render::fit_scale(m, {80, 50});
  ASSERT_TRUE(got) << got.error().to_string();
  const render::ScreenSize s = render::screen_size(m);
  EXPECT_EQ(s.width, got->width);
  EXPECT_EQ(s.height, got->height);
  EXPECT_TRUE(s.width <= 80 && s.height <= 50);
  EXPECT_GT(m.objects[0].lods[0].units_per_voxel, before);
  core::Model bigger = m;  // a little more no longer fits
  for (auto& o : bigger.objects)
    for (auto& l : o.lods) l.units_per_voxel *= 1.01f;
  const render::ScreenSize b = render::screen_size(bigger);
  EXPECT_FALSE(b.width <= 80 && b.height <= 50);
  core::Model empty;
  EXPECT_FALSE(render::fit_scale(empty, {80, 50}));
}

}  // namespace
}  // namespace cvrsplat
