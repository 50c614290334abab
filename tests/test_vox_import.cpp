// .vox import: normal codes, flat faces, palette and shading, the 28
// real .vox models, axes and rotation, malformed input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>

#include <unistd.h>
#include <set>

#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "import/normal_code.h"
#include "import/shade_palette.h"
#include "import/vox_import.h"
#include "render/light_table.h"
#include "tests/testutil.h"

namespace fs = std::filesystem;
using namespace cvrsplat;

namespace {

double angle_deg(const core::Vec3f& a, const core::Vec3f& b) {
  const double d = std::fabs(double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2]);
  return std::acos(std::min(1.0, d)) * 180 / M_PI;  // sign-free: the code stores an axis
}

import::VoxScene one_model(import::VoxModel m) {
  import::VoxScene s;
  s.version = 150;
  s.models.push_back(std::move(m));
  s.palette = import::vox_default_palette();
  s.instances.push_back({0, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {}, {}});
  return s;
}

import::VoxModel box(int sx, int sy, int sz, uint8_t colour) {
  import::VoxModel m{sx, sy, sz, {}};
  for (int z = 0; z < sz; ++z)
    for (int y = 0; y < sy; ++y)
      for (int x = 0; x < sx; ++x) m.voxels.push_back({uint8_t(x), uint8_t(y), uint8_t(z), colour});
  return m;
}

core::Model convert(const import::VoxScene& s, import::VoxImportOptions o = {}) {
  auto m = import::model_from_vox(s, o);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().to_string());
  return m.ok() ? std::move(m).value() : core::Model{};
}

// Minimal independent reader: the SIZE/XYZI pairs of a .vox, nothing else.
struct RawModel { int sx, sy, sz; std::set<std::array<int, 3>> cells; };
std::vector<RawModel> raw_models(const std::vector<uint8_t>& b) {
  auto i32 = [&](size_t o) { return int32_t(b[o] | b[o + 1] << 8 | b[o + 2] << 16 | uint32_t(b[o + 3]) << 24); };
  std::vector<RawModel> out;
  size_t o = 20;
  while (o + 12 <= b.size()) {
    const std::string id(b.begin() + long(o), b.begin() + long(o) + 4);
    const size_t n = size_t(i32(o + 4)), m = size_t(i32(o + 8));
    if (id == "SIZE") out.push_back({i32(o + 12), i32(o + 16), i32(o + 20), {}});
    if (id == "XYZI")
      for (int k = 0; k < i32(o + 12); ++k) {
        const size_t v = o + 16 + 4 * size_t(k);
        out.back().cells.insert({b[v], b[v + 1], b[v + 2]});
      }
    o += 12 + n + m;
  }
  return out;
}

// Voxels with at least one empty 6-neighbour (outside the model counts as empty).
std::set<std::array<int, 3>> surface_of(const RawModel& m) {
  std::set<std::array<int, 3>> s;
  for (const auto& c : m.cells) {
    if (c[0] >= m.sx || c[1] >= m.sy || c[2] >= m.sz) continue;
    const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& e : d)
      if (!m.cells.count({c[0] + e[0], c[1] + e[1], c[2] + e[2]})) { s.insert(c); break; }
  }
  return s;
}

std::vector<uint8_t> file_bytes(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

std::vector<std::string> vox_files() {
  std::vector<std::string> out;
  const std::string dir = test::voxels_dir();
  if (dir.empty()) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".vox") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(NormalCode, RandomUnitVectorsWithinTheGridsWorstAngle) {
  std::mt19937 rng(12345);
  std::normal_distribution<float> g(0.f, 1.f);
  const auto& table = core::normal_table();
  double worst = 0;
  for (int i = 0; i < 100000; ++i) {
    core::Vec3f n{g(rng), g(rng), g(rng)};
    const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (float& c : n) c /= len;
    const uint16_t code = import::encode_normal(n);
    ASSERT_LT(code, 2048);
    worst = std::max(worst, angle_deg(table[code], n));
  }
  // The farthest points of the grid: between two bands and two azimuths.
  double corner = 0;
  for (int b = 0; b < 23; ++b)
    for (int a = 0; a < 88; ++a) {
      const double th = (b + 0.5) * M_PI / 46, ph = (a + 0.5) * M_PI / 44;
      const core::Vec3f n{float(std::cos(ph) * std::sin(th)), float(-std::sin(ph) * std::sin(th)), float(std::cos(th))};
      corner = std::max(corner, angle_deg(table[import::encode_normal(n)], n));
    }
  EXPECT_LE(corner, import::kNormalGridWorstDeg);
  EXPECT_LE(worst, corner + 1e-3);
  EXPECT_GT(worst, 2.0);  // the bound is not loose: random vectors come close to it
  std::printf("worst angle over 100,000 random unit vectors: %.4f deg (grid corners %.4f, bound %.4f)\n", worst,
              corner, import::kNormalGridWorstDeg);
}

TEST(NormalCode, EveryCodeEncodesToAVectorWithItsOwnDirection) {
  const auto& table = core::normal_table();
  for (int c = 0; c < 2048; ++c) {
    const uint16_t back = import::encode_normal(table[c]);
    EXPECT_LT(angle_deg(table[back], table[c]), 0.05) << c;  // float rounding; φ = 0 and 2π are one axis
    const core::Vec3f neg{-table[c][0], -table[c][1], -table[c][2]};
    EXPECT_EQ(import::encode_normal(neg), back) << "the stored hemisphere folds the sign";
  }
  EXPECT_EQ(import::encode_normal({0, 0, 1}), 0);
  EXPECT_EQ(import::encode_normal({0, 0, -1}), 0);
  EXPECT_EQ(import::encode_normal({0, 0, 0}), 0);
}

TEST(EngineLevel, DocumentedSamplesOfTheDefaultLight) {
  // engine-render §1.3: the default light gives a2L = 14, a1L = 33 and these levels.
  const auto a = import::light_angles({-0.57735f, 0.57735f, 0.57735f});
  EXPECT_EQ(a, (std::array<int, 2>{14, 33}));
  const std::pair<int, int> samples[] = {{0, 8}, {44, 10}, {89, 7}, {1000, 13}, {2047, 9}};
  for (const auto& [n, level] : samples) EXPECT_EQ(import::engine_level(14, 33, uint16_t(n)), level) << n;
  EXPECT_EQ(import::face_level(), 22);  // the one-band offset of §1.3 keeps it below 23
}

TEST(EngineLevel, SameAsTheRenderersLightTable) {
  // core keeps its own copy of the closed form (core must not depend on render/);
  // it has to agree with the renderer's table everywhere.
  for (int a2 = 0; a2 < 24; ++a2)
    for (int a1 = 0; a1 < 89; a1 += 4) {
      const uint8_t* row = render::light_row({a2, a1});
      for (int n = 0; n < 2048; ++n) ASSERT_EQ(import::engine_level(a2, a1, uint16_t(n)), row[n]) << a2 << " " << a1 << " " << n;
    }
  const core::Vec3f l{-0.3f, 0.5f, -0.8f};
  const auto a = import::light_angles(l);
  const auto r = render::quantise_light(-l[0], -l[1], -l[2]);  // folded already
  EXPECT_EQ(a, (std::array<int, 2>{r.a2L, r.a1L}));
}

TEST(VoxImport, FlatFacesOfACubeHaveOneCodeAndOneLevel) {
  const int n = 20, r = 3;
  import::VoxImportOptions o;
  o.normal_radius = r;
  const core::Model m = convert(one_model(box(n, n, n, 1)), o);
  ASSERT_EQ(m.objects.size(), 1u);
  const auto& v = m.objects[0].lods[0].voxels;
  EXPECT_EQ(v.size(), size_t(n * n * n - (n - 2) * (n - 2) * (n - 2)));
  const auto light = import::light_angles({-0.57735f, 0.57735f, 0.57735f});
  // Per face (axis, side): the codes and engine levels of voxels farther than r from its edges.
  std::map<int, std::set<int>> codes, levels;
  const int lo = -n / 2, hi = lo + n - 1;
  for (size_t i = 0; i < v.size(); ++i) {
    const int p[3] = {v.x[i], v.y[i], v.z[i] + lo};  // c2 starts at 0: recentre
    for (int a = 0; a < 3; ++a) {
      if (p[a] != lo && p[a] != hi) continue;
      bool interior = true;
      for (int b = 0; b < 3; ++b)
        if (b != a && (p[b] - lo <= r || hi - p[b] <= r)) interior = false;
      if (!interior) continue;
      const int face = a * 2 + (p[a] == hi);
      codes[face].insert(v.normal[i]);
      levels[face].insert(import::engine_level(light[0], light[1], v.normal[i]));
    }
  }
  ASSERT_EQ(codes.size(), 6u);
  const auto& table = core::normal_table();
  for (const auto& [face, set] : codes) {
    EXPECT_EQ(set.size(), 1u) << "face " << face;
    EXPECT_EQ(levels[face].size(), 1u) << "face " << face;
    core::Vec3f axis{0, 0, 0};
    axis[face / 2] = 1;
    EXPECT_LT(angle_deg(table[*set.begin()], axis), 1e-3) << "face " << face;
  }
}

TEST(VoxImport, ThinPlateGetsItsAxis) {
  const core::Model m = convert(one_model(box(16, 16, 1, 1)));
  const auto& v = m.objects[0].lods[0].voxels;
  ASSERT_EQ(v.size(), 256u);
  size_t vertical = 0;
  for (size_t i = 0; i < v.size(); ++i) vertical += v.normal[i] == 0;
  EXPECT_GE(vertical, 100u);  // the interior (6x6 minus its rim) points up, not sideways
}

TEST(VoxImport, PaletteShadeAndMaterial) {
  import::VoxScene s = one_model(box(8, 8, 8, 1));
  s.models[0].voxels[0][3] = 2;  // one voxel of another colour (a corner: on the surface)
  s.palette[1] = {200, 60, 30};
  s.palette[2] = {30, 90, 200};
  import::VoxImportOptions o;
  o.material = true;
  const core::Model m = convert(s, o);
  EXPECT_EQ(m.first_index, 10);
  EXPECT_EQ(m.last_index, 245);
  for (uint8_t e : m.shade) {
    EXPECT_GE(e, 10);
    EXPECT_LE(e, 245);
  }
  for (int i : {0, 1, 9, 246, 255}) EXPECT_EQ(m.palette[i], (import::Rgb8{0, 0, 0}));
  const int lf = import::face_level();
  EXPECT_GE(lf, 20);
  std::set<int> materials(m.objects[0].lods[0].voxels.colour.begin(), m.objects[0].lods[0].voxels.colour.end());
  EXPECT_EQ(materials, (std::set<int>{10, 11}));
  ASSERT_TRUE(m.material.has_value());
  EXPECT_EQ(m.material->count, 236);
  auto bytes = core::write_cvr(m);
  ASSERT_TRUE(bytes.ok());
  auto back = core::read_cvr(*bytes);
  ASSERT_TRUE(back.ok() && back->material.has_value());
  EXPECT_EQ(back->material->table, m.material->table);
  EXPECT_EQ(back->shade, m.shade);
  EXPECT_EQ(back->palette, m.palette);
  for (int k = 0; k < 2; ++k) {
    const import::Rgb8 in = s.palette[1 + k];
    // The input colour itself at the face level, exactly, in both tables.
    EXPECT_EQ(m.palette[m.shade_at(lf, 10 + k)], in);
    const uint16_t rgb555 = uint16_t((in[0] * 31 + 127) / 255 << 10 | (in[1] * 31 + 127) / 255 << 5 | (in[2] * 31 + 127) / 255);
    EXPECT_EQ(m.material->table[lf * 256 + 10 + k], rgb555);
    // Level 0 darkest, brightness rising with the level.
    int prev = -1;
    for (int l = 0; l <= lf; ++l) {
      const auto c = m.palette[m.shade_at(l, 10 + k)];
      const int lum = c[0] * 2 + c[1] * 5 + c[2];
      EXPECT_GE(lum, prev) << "level " << l;
      prev = lum;
    }
  }
}

TEST(VoxImport, DefaultPaletteOfTheSpec) {
  const auto& p = import::vox_default_palette();
  EXPECT_EQ(p[0], (import::Rgb8{0, 0, 0}));
  EXPECT_EQ(p[1], (import::Rgb8{255, 255, 255}));
  EXPECT_EQ(p[2], (import::Rgb8{255, 255, 204}));   // 0xffccffff
  EXPECT_EQ(p[7], (import::Rgb8{255, 204, 255}));   // 0xffffccff
  EXPECT_EQ(p[37], (import::Rgb8{204, 255, 255}));  // 0xffffffcc
  EXPECT_EQ(p[215], (import::Rgb8{0, 0, 51}));      // 0xff330000
  EXPECT_EQ(p[216], (import::Rgb8{238, 0, 0}));     // 0xff0000ee
  EXPECT_EQ(p[226], (import::Rgb8{0, 238, 0}));     // 0xff00ee00
  EXPECT_EQ(p[236], (import::Rgb8{0, 0, 238}));     // 0xffee0000
  EXPECT_EQ(p[255], (import::Rgb8{17, 17, 17}));    // 0xff111111
}

TEST(VoxImport, BytesWithoutRgbaUseTheDefaultPalette) {
  test::Bytes b;
  b.raw({'V', 'O', 'X', ' '}).u32(150).raw({'M', 'A', 'I', 'N'}).u32(0).u32(24 + 24);
  b.raw({'S', 'I', 'Z', 'E'}).u32(12).u32(0).u32(2).u32(1).u32(1);
  b.raw({'X', 'Y', 'Z', 'I'}).u32(12).u32(0).u32(2).raw({0, 0, 0, 2}).raw({1, 0, 0, 2});
  auto scene = import::parse_vox(b.b, "tiny");
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  EXPECT_FALSE(scene->has_rgba);
  const core::Model m = convert(*scene);
  EXPECT_EQ(m.palette[m.shade_at(import::face_level(), 10)], (import::Rgb8{255, 255, 204}));
  // Every prefix is either a valid scene or an Error, never a crash.
  for (size_t len = 0; len < b.b.size(); ++len) {
    auto r = import::parse_vox(std::span<const uint8_t>(b.b.data(), len), "prefix");
    ASSERT_FALSE(r.ok()) << len;
    EXPECT_EQ(r.error().kind, core::ErrorKind::format) << r.error().to_string();
  }
  std::vector<uint8_t> bad = b.b;
  bad[4] = 99;  // version 99
  auto v99 = import::parse_vox(bad);
  ASSERT_FALSE(v99.ok());
  EXPECT_EQ(v99.error().kind, core::ErrorKind::format);
  EXPECT_EQ(v99.error().offset, 4u);  // the version field
}

// Found by fuzz_vox: an XYZI chunk with 0 voxels copied 0 bytes into a null
// pointer (undefined behaviour, reported by UBSan). An empty model parses.
TEST(VoxImport, EmptyModelParses) {
  test::Bytes b;
  b.raw({'V', 'O', 'X', ' '}).u32(150).raw({'M', 'A', 'I', 'N'}).u32(0).u32(24 + 16);
  b.raw({'S', 'I', 'Z', 'E'}).u32(12).u32(0).u32(2).u32(1).u32(1);
  b.raw({'X', 'Y', 'Z', 'I'}).u32(4).u32(0).u32(0);
  auto scene = import::parse_vox(b.b, "empty");
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  ASSERT_EQ(scene->models.size(), 1u);
  EXPECT_TRUE(scene->models[0].voxels.empty());
}

TEST(VoxImport, AxesAndRotation) {
  // An L of three voxels: (0,0,0), (1,0,0) and (0,1,0), plus one on top of the first.
  import::VoxModel l{2, 2, 2, {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}}};
  auto positions = [](const core::Model& m) {
    std::set<std::array<int, 3>> s;
    const auto& v = m.objects[0].lods[0].voxels;
    for (size_t i = 0; i < v.size(); ++i) s.insert({v.x[i], v.y[i], v.z[i]});
    return s;
  };
  // c = (x, -y, z), then centred: extent 2 -> min -1 in c0 and c1, c2 from 0.
  EXPECT_EQ(positions(convert(one_model(l))),
            (std::set<std::array<int, 3>>{{-1, 0, 0}, {0, 0, 0}, {-1, -1, 0}, {-1, 0, 1}}));
  import::VoxImportOptions o;
  o.rotate = 1;  // (c0, c1) -> (-c1, c0), then centred again
  EXPECT_EQ(positions(convert(one_model(l), o)),
            (std::set<std::array<int, 3>>{{-1, -1, 0}, {-1, 0, 0}, {0, -1, 0}, {-1, -1, 1}}));
}

TEST(VoxImport, AllRealModelsConvertWithTheirSurfaceVoxels) {
  const auto files = vox_files();
  if (files.empty()) GTEST_SKIP() << "no .vox test data (set CVRSPLAT_VOXELS or ../shared/testdata/voxels)";
  EXPECT_EQ(files.size(), 28u);
  size_t total = 0, groups = 0, blocks = 0, objects = 0;
  for (const auto& path : files) {
    auto scene = import::parse_vox(file_bytes(path), path);
    ASSERT_TRUE(scene.ok()) << scene.error().to_string();
    import::VoxImportOptions o;
    auto model = import::model_from_vox(*scene, o);
    ASSERT_TRUE(model.ok()) << path << ": " << model.error().to_string();
    core::WriteStats st;
    auto bytes = core::write_cvr(*model, {}, &st);
    ASSERT_TRUE(bytes.ok()) << path << ": " << bytes.error().to_string();
    auto d = core::read_cvr(*bytes, path);
    ASSERT_TRUE(d.ok()) << d.error().to_string();
    const auto raw = raw_models(file_bytes(path));
    ASSERT_EQ(d->objects.size(), scene->instances.size()) << path;
    for (size_t k = 0; k < scene->instances.size(); ++k) {
      const auto& inst = scene->instances[k];
      const auto surface = surface_of(raw[size_t(inst.model)]);
      const auto& obj = d->objects[k];
      const size_t got = obj.lods.empty() ? 0 : obj.lods[0].voxels.size();
      EXPECT_EQ(got, surface.size()) << path << " object " << k;
      total += got;
      ++objects;
      if (obj.lods.empty()) continue;
      const auto& b = obj.lods[0];
      EXPECT_EQ(b.chains_drawn_by_engine(), b.chains.size()) << path;
      groups += b.jump_groups() ? b.chains.size() : 1;
      ++blocks;
      // Positions: the documented mapping c = (x, -y, z) of R·(v - floor(size/2)), up to one shift.
      const auto& R = inst.rotation;
      const auto& rm = raw[size_t(inst.model)];
      std::set<std::array<int, 3>> want, have;
      for (const auto& c : surface) {
        const int q[3] = {c[0] - rm.sx / 2, c[1] - rm.sy / 2, c[2] - rm.sz / 2};
        const int w[3] = {R[0] * q[0] + R[1] * q[1] + R[2] * q[2], R[3] * q[0] + R[4] * q[1] + R[5] * q[2],
                          R[6] * q[0] + R[7] * q[1] + R[8] * q[2]};
        want.insert({w[0], -w[1], w[2]});
      }
      for (size_t i = 0; i < b.voxels.size(); ++i) have.insert({b.voxels.x[i], b.voxels.y[i], b.voxels.z[i]});
      ASSERT_FALSE(want.empty());
      const std::array<int, 3> shift{(*have.begin())[0] - (*want.begin())[0], (*have.begin())[1] - (*want.begin())[1],
                                     (*have.begin())[2] - (*want.begin())[2]};
      std::set<std::array<int, 3>> moved;
      for (const auto& p : want) moved.insert({p[0] + shift[0], p[1] + shift[1], p[2] + shift[2]});
      EXPECT_EQ(moved, have) << path << " object " << k;
    }
  }
  std::printf("%zu files, %zu objects, %zu surface voxels, %zu chains in %zu LOD-0 blocks\n", files.size(),
              objects, total, groups, blocks);
}

TEST(VoxImport, CommittedConversionsAreWhatConvertWritesNow) {
  const std::string vox = test::voxels_dir();
  if (vox.empty()) GTEST_SKIP() << "no .vox test data (set CVRSPLAT_VOXELS or ../shared/testdata/voxels)";
  const std::string golden = test::source_dir() + "/golden";
  const std::pair<std::string, std::string> folders[] = {
      {"inputs/mmmm", "mmmm"}, {"inputs/floooh", "floooh"}, {"openhv", "openhv"}};
  size_t checked = 0;
  for (const auto& [out_dir, src_dir] : folders) {
    for (const auto& e : fs::directory_iterator(golden + "/" + out_dir)) {
      if (e.path().extension() != ".cvr") continue;
      const std::string stem = e.path().stem().string();
      import::VoxImportOptions o;
      o.name = stem;  // what `cvrsplat convert` uses by default
      auto m = import::load_vox(vox + "/" + src_dir + "/" + stem + ".vox", o);
      ASSERT_TRUE(m.ok()) << m.error().to_string();
      auto bytes = core::write_cvr(*m);
      ASSERT_TRUE(bytes.ok());
      EXPECT_TRUE(*bytes == file_bytes(e.path().string()))
          << e.path() << " differs from a fresh conversion; see golden/inputs/README.md";
      ++checked;
    }
  }
  EXPECT_EQ(checked, 28u);
}

TEST(VoxImport, CorruptedFilesGiveErrorsOrModelsNeverCrashes) {
  const std::string dir = test::voxels_dir();
  if (dir.empty()) GTEST_SKIP() << "no .vox test data (set CVRSPLAT_VOXELS or ../shared/testdata/voxels)";
  size_t parsed = 0, converted = 0;
  for (const char* name : {"/openhv/battleship.vox", "/mmmm/chr_cop2.vox"}) {
    const auto good = file_bytes(dir + name);
    ASSERT_FALSE(good.empty());
    std::mt19937 rng(7);
    for (int iter = 0; iter < 120; ++iter) {
      std::vector<uint8_t> b = good;
      if (iter % 3 == 0) b.resize(rng() % b.size());  // truncated
      const int flips = 1 + int(rng() % 8);
      for (int f = 0; f < flips && !b.empty(); ++f) b[rng() % b.size()] = uint8_t(rng());
      auto scene = import::parse_vox(b, "corrupt");
      if (!scene.ok()) continue;
      ++parsed;
      import::VoxImportOptions o;
      auto model = import::model_from_vox(*scene, o);
      if (!model.ok()) continue;
      ++converted;
      EXPECT_TRUE(core::write_cvr(*model).ok());
    }
  }
  std::printf("of 240 corrupted files %zu parsed and %zu converted\n", parsed, converted);
}

TEST(VoxImport, SceneGraphTranslationsAndRotations) {
  // The spec's example rotation: rows (0 1 0), (0 0 -1), (-1 0 0).
  const int r = (1 << 0) | (2 << 2) | (0 << 4) | (1 << 5) | (1 << 6);
  const auto file = test::vox_file({test::vox_model(3, 1, 1, {{0, 0, 0, 1}, {1, 0, 0, 1}, {2, 0, 0, 1}}),  // a bar along x
                                    test::vox_trn(0, 1), test::vox_grp(1, {2, 4}),
                                    test::vox_trn(2, 3, "plain", "", "10 0 0"), test::vox_shp(3, 0),
                                    test::vox_trn(4, 5, "turned", std::to_string(r), "-10 0 5"),
                                    test::vox_shp(5, 0)});
  auto scene = import::parse_vox(file, "graph");
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  ASSERT_EQ(scene->instances.size(), 2u);
  EXPECT_EQ(scene->instances[0].name, "plain");
  EXPECT_EQ(scene->instances[0].translation, (std::array<int, 3>{10, 0, 0}));
  EXPECT_EQ(scene->instances[1].name, "turned");
  EXPECT_EQ(scene->instances[1].rotation, (std::array<int, 9>{0, 1, 0, 0, 0, -1, -1, 0, 0}));
  EXPECT_EQ(scene->instances[1].translation, (std::array<int, 3>{-10, 0, 5}));
  const core::Model m = convert(*scene);
  ASSERT_EQ(m.objects.size(), 2u);
  auto positions = [&](size_t o) {
    std::set<std::array<int, 3>> s;
    const auto& v = m.objects[o].lods[0].voxels;
    for (size_t i = 0; i < v.size(); ++i) s.insert({v.x[i], v.y[i], v.z[i]});
    return s;
  };
  // World points: plain = (9..11, 0, 0); turned = R·(-1..1, 0, 0) + (-10, 0, 5) = (-10, 0, 4..6).
  // c = (x, -y, z), then shifted: c0 spans -10..11 (extent 22 -> min -11, shift -1), c2 starts at 0.
  EXPECT_EQ(positions(0), (std::set<std::array<int, 3>>{{8, 0, 0}, {9, 0, 0}, {10, 0, 0}}));
  EXPECT_EQ(positions(1), (std::set<std::array<int, 3>>{{-11, 0, 4}, {-11, 0, 5}, {-11, 0, 6}}));
}

TEST(ConvertCli, VoxToCvrAndErrors) {
  const std::string vox = test::voxels_dir();
  if (vox.empty()) GTEST_SKIP() << "no .vox test data (set CVRSPLAT_VOXELS or ../shared/testdata/voxels)";
  const fs::path out = fs::temp_directory_path() / ("cvrsplat_convert_" + std::to_string(::getpid()) + ".cvr");
  const std::string exe = CVRSPLAT_EXE;
  auto run = test::run_command(exe + " convert " + vox + "/mmmm/chr_cop2.vox '" + out.string() +
                               "' --lods 2 --material --name cop --rotate 2 --bridge 12");
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("object 0 lod 1"), std::string::npos) << run.out;
  auto m = core::load_cvr(out.string());
  ASSERT_TRUE(m.ok()) << m.error().to_string();
  EXPECT_EQ(m->db_name, "cop");
  EXPECT_TRUE(m->material.has_value());
  ASSERT_EQ(m->objects.size(), 1u);
  EXPECT_EQ(m->objects[0].lods.size(), 2u);
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
  fs::remove(out);
  EXPECT_EQ(test::run_command(exe + " convert /nonexistent.vox '" + out.string() + "'").code, 1);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(test::run_command(exe + " convert only_one_argument.vox").code, 2);
  EXPECT_EQ(test::run_command(exe + " convert a.vox b.cvr --lods 0").code, 2);
}
