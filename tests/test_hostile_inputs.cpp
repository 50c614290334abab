// Hostile input files (classes 1, 5, 6, 7, 11): each input is built
// here by a generator, never copied; memory is asserted by counting
// allocations (tests/alloc_counter.h), never by time.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/chunks.h"
#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "import/vox_import.h"
#include "io/sha256.h"
#include "sheet/recipe.h"
#include "units/game_dir.h"
#include "units/unit_assets.h"
#include "tests/alloc_counter.h"
#include "tests/testutil.h"

using namespace cvrsplat;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test, removed afterwards.
class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cvrsplat_hostile_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::vector<uint8_t>& bytes) const {
    std::ofstream out(path(name), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return path(name);
  }
  std::string write(const std::string& name, const std::string& text) const {
    return write(name, std::vector<uint8_t>(text.begin(), text.end()));
  }
  std::string fifo(const std::string& name) const {
    EXPECT_EQ(::mkfifo(path(name).c_str(), 0600), 0);
    return path(name);
  }
  std::string subdir(const std::string& name) const {
    fs::create_directories(dir_ / name);
    return path(name);
  }
  static test::CommandRun cli(const std::string& args) {
    return test::run_command(std::string(CVRSPLAT_EXE) + " " + args);
  }

  fs::path dir_;
};

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// The kind is the contract; WHAT tells which of the checks of that kind fired.
template <class T>
void expect_fails_with(const core::Result<T>& r, core::ErrorKind kind, const std::string& what) {
  ASSERT_FALSE(r.ok()) << "expected an error with: " << what;
  EXPECT_EQ(r.error().kind, kind) << r.error().to_string();
  EXPECT_TRUE(has(r.error().message, what)) << r.error().to_string();
}

}  // namespace

// ---- class 1: nesting depth, and `info`'s output stays linear in the input ----

TEST_F(Hostile, InfoRefusesNestingBeyondTheCapAndItsTextStaysLinear) {
  const std::string deep = write("deep.cvr", test::nested_containers(core::kTagSceneContainer, 15000));
  auto run = cli("info '" + deep + "'");
  EXPECT_EQ(run.code, 1) << run.out.substr(0, 400);
  EXPECT_TRUE(has(run.out, "deeper than 64")) << run.out.substr(0, 400);
  EXPECT_LT(run.out.size(), 4096u);

  const auto at_cap = test::nested_containers(core::kTagSceneContainer, core::kMaxChunkDepth - 1);
  run = cli("info '" + write("cap.cvr", at_cap) + "'");
  EXPECT_EQ(run.code, 0) << run.out.substr(0, 400);
  // One line per chunk, each indented by at most 4 × 63 spaces: linear in the bytes.
  EXPECT_LE(run.out.size(), 40 * at_cap.size()) << run.out.size();
}

// ---- class 5: a directory or FIFO where a file is expected ----

TEST_F(Hostile, EveryInputReaderRefusesDirectoriesAndFifosAtOnce) {
  const std::string dir = subdir("model.cvr"), pipe = fifo("pipe.cvr");
  struct Case { std::string path, expect; };
  for (const Case& c : {Case{dir, "is a directory"}, Case{pipe, "not a regular file"}}) {
    expect_fails_with(core::read_file_bytes(c.path), core::ErrorKind::io, c.expect);
    expect_fails_with(core::load_cvr(c.path), core::ErrorKind::io, c.expect);
    expect_fails_with(import::load_vox(c.path, {}), core::ErrorKind::io, c.expect);
    expect_fails_with(sheet::read_recipe(c.path), core::ErrorKind::io, c.expect);
    expect_fails_with(io::sha256_file(c.path), core::ErrorKind::io, c.expect);
  }
  // Game files: alpha.txt as a FIFO, palette.pcx as a directory.
  const std::string game = subdir("game");
  EXPECT_EQ(::mkfifo((fs::path(game) / "alpha.txt").c_str(), 0600), 0);
  fs::create_directories(fs::path(game) / "palette.pcx");
  auto gd = units::GameDir::open(game);
  ASSERT_TRUE(gd.ok()) << gd.error().to_string();
  expect_fails_with(gd->read("alpha.txt"), core::ErrorKind::io, "not a regular file");
  expect_fails_with(gd->read("palette.pcx"), core::ErrorKind::io, "is a directory");
  // A missing file is not_found and carries the errno text.
  expect_fails_with(core::read_file_bytes(path("missing.cvr")), core::ErrorKind::not_found,
                    "No such file or directory");
  expect_fails_with(gd->read("nothing.txt"), core::ErrorKind::not_found, "not found");
}

TEST_F(Hostile, CommandsFailAtOnceOnADirectoryOrFifo) {
  const std::string dir = subdir("in.cvr"), pipe = fifo("in_pipe.cvr");
  for (const std::string& in : {dir, pipe}) {
    const char* expect = in == dir ? "is a directory" : "not a regular file";
    std::vector<std::string> commands{"info '" + in + "'", "convert '" + in + "' '" + path("x.cvr") + "'",
                                      "render '" + in + "' -o '" + path("x.png") + "'",
                                      "sheet --recipe '" + in + "' -o '" + path("out") + "'"};
    if (in == pipe) commands.push_back("sheet '" + in + "' -o '" + path("out") + "'");  // a folder is a batch
    for (const std::string& args : commands) {
      const auto run = cli(args);
      EXPECT_EQ(run.code, 1) << args << "\n" << run.out;
      EXPECT_TRUE(has(run.out, expect)) << args << "\n" << run.out;
      EXPECT_FALSE(has(run.out, "bad_alloc")) << args;
    }
  }
}

// ---- class 6: .vox scene graphs ----

namespace {
std::vector<std::array<uint8_t, 4>> two_voxels() { return {{1, 1, 1, 1}, {2, 1, 1, 1}}; }

core::Result<import::VoxScene> parse(const std::vector<uint8_t>& b) { return import::parse_vox(b, "hostile.vox"); }

void expect_error(const std::vector<uint8_t>& file, core::ErrorKind kind, const std::string& what) {
  auto s = parse(file);
  ASSERT_FALSE(s.ok()) << what << ": parsed with " << s->instances.size() << " instances";
  EXPECT_EQ(s.error().kind, kind) << s.error().to_string();
  EXPECT_TRUE(has(s.error().message, what)) << s.error().to_string();
}
}  // namespace

TEST(HostileVox, CyclesInTheSceneGraphAreErrors) {
  const auto model = test::vox_model(4, 4, 4, two_voxels());
  // An nGRP that lists itself (the 96-byte case), and a longer loop T -> G -> T.
  expect_error(test::vox_file({model, test::vox_trn(0, 1), test::vox_grp(1, {1})}), core::ErrorKind::format,
               "cycle");
  expect_error(test::vox_file({model, test::vox_trn(0, 1), test::vox_grp(1, {2, 3}), test::vox_trn(2, 1),
                               test::vox_trn(3, 4), test::vox_shp(4, 0)}),
               core::ErrorKind::format, "cycle");
  // The same node twice under a group is sharing, not a cycle.
  auto shared = parse(test::vox_file({model, test::vox_trn(0, 1), test::vox_grp(1, {2, 2}), test::vox_trn(2, 3),
                                      test::vox_shp(3, 0)}));
  ASSERT_TRUE(shared.ok()) << shared.error().to_string();
  EXPECT_EQ(shared->instances.size(), 2u);
}

TEST(HostileVox, DepthInstanceAndExpansionCapsAreErrorsWithinBoundedMemory) {
  const auto model = test::vox_model(4, 4, 4, two_voxels());
  // 70 nested transforms: deeper than 64 levels (was dropped silently).
  std::vector<test::Bytes> chain{model};
  for (int i = 0; i < 70; ++i) chain.push_back(test::vox_trn(i, i + 1));
  chain.push_back(test::vox_shp(70, 0));
  expect_error(test::vox_file(chain), core::ErrorKind::limit, "deeper than 64");
  // 64 levels exactly still import.
  std::vector<test::Bytes> ok_chain{model};
  for (int i = 0; i < 63; ++i) ok_chain.push_back(test::vox_trn(i, i + 1));
  ok_chain.push_back(test::vox_shp(63, 0));
  ASSERT_TRUE(parse(test::vox_file(ok_chain)).ok());

  // 70,000 instances under one group (took 8.7 GB): the cap, before the placing.
  std::vector<int> kids;
  std::vector<test::Bytes> wide{model, test::vox_trn(0, 1)};
  for (int i = 0; i < 70000; ++i) {
    kids.push_back(2 + 2 * i);
    wide.push_back(test::vox_trn(2 + 2 * i, 3 + 2 * i));
    wide.push_back(test::vox_shp(3 + 2 * i, 0));
  }
  wide.insert(wide.begin() + 2, test::vox_grp(1, kids));
  const auto wide_file = test::vox_file(wide);
  const uint64_t before = test::allocated_bytes();
  expect_error(wide_file, core::ErrorKind::limit, "more than 4096 shape instances");
  const uint64_t used = test::allocated_bytes() - before;
  // The node table is proportional to the file; the instances stop at the cap.
  EXPECT_LE(used, 16 * wide_file.size() + uint64_t(import::kMaxVoxInstances) * 256) << used;
  std::printf("70,000 instances: %.1f MB allocated for a %.1f MB file\n", double(used) / 1e6,
              double(wide_file.size()) / 1e6);

  // 40 levels of groups each listing the next twice, nothing at the bottom: 2^40
  // paths and no instance at all; the visit cap ends the walk.
  std::vector<test::Bytes> fan{model, test::vox_trn(0, 1)};
  for (int i = 1; i <= 40; ++i) fan.push_back(test::vox_grp(i, {i + 1, i + 1}));
  expect_error(test::vox_file(fan), core::ErrorKind::limit, "node visits");
}

TEST(HostileVox, TranslationsThatWouldWrapAreErrors) {
  const auto model = test::vox_model(4, 4, 4, two_voxels());
  expect_error(test::vox_file({model, test::vox_trn(0, 1, "", "", "2147483600 0 0"), test::vox_shp(1, 0)}),
               core::ErrorKind::limit, "beyond");
  expect_error(test::vox_file({model, test::vox_trn(0, 1, "", "", "0 -2147483648 0"), test::vox_shp(1, 0)}),
               core::ErrorKind::limit, "beyond");
  // Each within the cap, their sum along the path not.
  const std::string t = std::to_string(import::kMaxVoxTranslation) + " 0 0";
  expect_error(test::vox_file({model, test::vox_trn(0, 1, "", "", t), test::vox_trn(1, 2, "", "", t),
                               test::vox_shp(2, 0)}),
               core::ErrorKind::limit, "adds up to");
  // Far but within the cap: parsed, then refused by the int16 check of the import.
  auto far = parse(test::vox_file({model, test::vox_trn(0, 1), test::vox_grp(1, {2, 4}),
                                   test::vox_trn(2, 3, "", "", "-20000 0 0"), test::vox_shp(3, 0),
                                   test::vox_trn(4, 5, "", "", "20000 0 0"), test::vox_shp(5, 0)}));
  ASSERT_TRUE(far.ok()) << far.error().to_string();
  auto wide_far = import::model_from_vox(*far, {});
  ASSERT_FALSE(wide_far.ok());
  EXPECT_EQ(wide_far.error().kind, core::ErrorKind::limit) << wide_far.error().to_string();
}

TEST(HostileVox, WorkFollowsTheVoxelsNotTheDeclaredGrid) {
  // 200 models declaring 256^3 with two voxels each: the grids span the voxels.
  std::vector<test::Bytes> models;
  for (int i = 0; i < 200; ++i) models.push_back(test::vox_model(256, 256, 256, {{100, 100, 100, 1}, {101, 100, 100, 1}}));
  auto scene = parse(test::vox_file(models));
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  const uint64_t before = test::allocated_bytes();
  auto m = import::model_from_vox(*scene, {});
  const uint64_t used = test::allocated_bytes() - before;
  ASSERT_TRUE(m.ok()) << m.error().to_string();
  EXPECT_EQ(m->objects.size(), 200u);
  EXPECT_LT(used, 16u << 20) << "200 declared 256^3 grids";  // each full grid alone is 2 x 16 MiB

  // Voxels at opposite corners of eight models: their boxes exceed the cell cap, refused before any grid.
  models.clear();
  for (int i = 0; i < 8; ++i) models.push_back(test::vox_model(256, 256, 256, {{0, 0, 0, 1}, {255, 255, 255, 1}}));
  scene = parse(test::vox_file(models));
  ASSERT_TRUE(scene.ok());
  const uint64_t before2 = test::allocated_bytes();
  auto refused = import::model_from_vox(*scene, {});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().kind, core::ErrorKind::limit);
  EXPECT_TRUE(has(refused.error().message, "grid cells")) << refused.error().to_string();
  EXPECT_LT(test::allocated_bytes() - before2, 1u << 20);
}

TEST(HostileVox, CroppingToTheVoxelsChangesNothingInTheOutput) {
  // A hollow-able 6x5x4 block with a notch, once in a tight SIZE and once inside 64^3.
  std::vector<std::array<uint8_t, 4>> tight, loose;
  for (uint8_t z = 0; z < 4; ++z)
    for (uint8_t y = 0; y < 5; ++y)
      for (uint8_t x = 0; x < 6; ++x) {
        if (x == 2 && y == 0 && z == 3) continue;
        tight.push_back({x, y, z, uint8_t(1 + (x + y) % 3)});
        loose.push_back({uint8_t(x + 20), uint8_t(y + 31), uint8_t(z + 7), uint8_t(1 + (x + y) % 3)});
      }
  auto a = import::model_from_vox(*parse(test::vox_file({test::vox_model(6, 5, 4, tight)})), {});
  auto b = import::model_from_vox(*parse(test::vox_file({test::vox_model(64, 64, 64, loose)})), {});
  ASSERT_TRUE(a.ok() && b.ok());
  const auto& va = a->objects[0].lods[0].voxels;
  const auto& vb = b->objects[0].lods[0].voxels;
  ASSERT_EQ(va.size(), vb.size());
  for (size_t i = 0; i < va.size(); ++i) {
    EXPECT_EQ(std::tie(va.x[i], va.y[i], va.z[i], va.normal[i], va.colour[i]),
              std::tie(vb.x[i], vb.y[i], vb.z[i], vb.normal[i], vb.colour[i]))
        << i;
  }
}

// ---- class 7: recipes ----

TEST_F(Hostile, RecipePartsAndSizeAreCapped) {
  auto recipe = [](size_t parts) {
    std::string s = "{\"parts\": [";
    for (size_t i = 0; i < parts; ++i) s += std::string(i ? "," : "") + "{\"file\": \"part" + std::to_string(i) + ".cvr\"}";
    return s + "]}";
  };
  auto at_cap = sheet::read_recipe(write("cap.json", recipe(sheet::kMaxRecipeParts)));
  ASSERT_TRUE(at_cap.ok()) << at_cap.error().to_string();
  EXPECT_EQ(at_cap->parts.size(), sheet::kMaxRecipeParts);
  auto over = sheet::read_recipe(write("over.json", recipe(sheet::kMaxRecipeParts + 1)));
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.error().kind, core::ErrorKind::limit);
  EXPECT_TRUE(has(over.error().message, "at most 256")) << over.error().to_string();
  // 100,000 parts (2.2 MB): refused by its size before a byte is parsed.
  const std::string big = write("big.json", recipe(100000));
  ASSERT_GT(fs::file_size(big), sheet::kMaxRecipeBytes);
  const uint64_t before = test::allocated_bytes();
  auto huge = sheet::read_recipe(big);
  EXPECT_LT(test::allocated_bytes() - before, 64u * 1024);
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error().kind, core::ErrorKind::limit);
  EXPECT_TRUE(has(huge.error().message, "over the limit")) << huge.error().to_string();
}

// ---- class 11: silent garbage with exit 0 ----

namespace {

// One red voxel at the origin, one frame, identity pose.
core::Model one_voxel() {
  core::Model m;
  m.db_name = m.palette_name = m.scene_name = "one";
  for (int l = 0; l < core::kLevels; ++l)
    for (int c = 0; c < core::kColours; ++c) m.shade[size_t(l * core::kColours + c)] = uint8_t(c);
  m.palette[10] = {200, 40, 40};
  m.frames = 1;
  core::Object o;
  o.name = "voxel";
  core::LodBlock lod;
  lod.units_per_voxel = 2;
  lod.voxels.resize(1);
  lod.voxels.x[0] = lod.voxels.y[0] = lod.voxels.z[0] = 0;
  lod.voxels.normal[0] = 0;
  lod.voxels.colour[0] = 10;
  lod.voxels.dir[0] = 0;
  o.lods.push_back(std::move(lod));
  o.has_animation = true;
  o.anim.flags = {0};
  o.anim.location = {core::Vec3f{0, 0, 0}};
  o.anim.matrix = {core::Mat3f{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  m.objects.push_back(std::move(o));
  m.declared_objects = 1;
  core::add_lod_chain(m, 1);
  return m;
}

std::vector<uint8_t> bytes_of(const core::Model& m) {
  auto b = core::write_cvr(m);
  EXPECT_TRUE(b.ok()) << b.error().to_string();
  return b.ok() ? std::move(b).value() : std::vector<uint8_t>{};
}

// The same file with its PALETTE_CONTAINER cut out (and the FILE size fixed).
std::vector<uint8_t> without_palette(std::vector<uint8_t> b) {
  auto tree = core::chunk_tree(b);
  EXPECT_TRUE(tree.ok());
  for (const core::ChunkNode& n : *tree)
    if (n.tag == core::kTagPaletteContainer) {
      b.erase(b.begin() + long(n.offset), b.begin() + long(n.offset + n.size));
      break;
    }
  const uint32_t size = uint32_t(b.size());
  for (int i = 0; i < 4; ++i) b[4 + size_t(i)] = uint8_t(size >> (8 * i));
  return b;
}

uint32_t png_width(const std::string& path) {  // IHDR width, big-endian at byte 16
  std::ifstream in(path, std::ios::binary);
  uint8_t h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  return uint32_t(h[16]) << 24 | uint32_t(h[17]) << 16 | uint32_t(h[18]) << 8 | h[19];
}

}  // namespace

TEST_F(Hostile, NothingToDrawFailsUnlessAllowed) {
  core::Model anim_only = one_voxel();
  anim_only.objects[0].lods.clear();  // like the game's A*.cvr: poses, no geometry
  const std::vector<std::pair<std::string, std::vector<uint8_t>>> cases{
      {"eight.cvr", test::chunk(core::kTagFile, {})}, {"anim_only.cvr", bytes_of(anim_only)}};
  for (const auto& [name, bytes] : cases) {
    // The previous case's --allow-empty run wrote these: start each case without them.
    fs::remove(path("r.png"));
    fs::remove_all(path("sheets"));
    const std::string in = write(name, bytes);
    auto run = cli("render '" + in + "' -o '" + path("r.png") + "'");
    EXPECT_EQ(run.code, 1) << name << "\n" << run.out;
    EXPECT_TRUE(has(run.out, "nothing to draw")) << run.out;
    EXPECT_FALSE(fs::exists(path("r.png")));
    run = cli("sheet '" + in + "' -o '" + path("sheets") + "' --no-progress");
    EXPECT_EQ(run.code, 1) << name << "\n" << run.out;
    EXPECT_TRUE(has(run.out, "nothing to draw")) << run.out;
    EXPECT_FALSE(fs::exists(path("sheets/" + fs::path(name).stem().string() + ".png")));
    // Asked for: written, exit 0.
    run = cli("render '" + in + "' -o '" + path("r.png") + "' --allow-empty");
    EXPECT_EQ(run.code, 0) << name << "\n" << run.out;
    run = cli("sheet '" + in + "' -o '" + path("sheets") + "' --no-progress --allow-empty");
    EXPECT_EQ(run.code, 0) << name << "\n" << run.out;
  }
  // The control: one voxel draws, with no warning.
  const auto run = cli("render '" + write("one.cvr", bytes_of(one_voxel())) + "' -o '" + path("one.png") + "'");
  EXPECT_EQ(run.code, 0) << run.out;
  EXPECT_FALSE(has(run.out, "warning")) << run.out;
}

TEST_F(Hostile, AFileWithoutAPaletteWarns) {
  const std::string in = write("nopal.cvr", without_palette(bytes_of(one_voxel())));
  auto m = core::load_cvr(in);
  ASSERT_TRUE(m.ok()) << m.error().to_string();
  EXPECT_FALSE(m->has_palette);
  EXPECT_TRUE(core::load_cvr(write("pal.cvr", bytes_of(one_voxel())))->has_palette);
  for (const std::string& args : {"render '" + in + "' -o '" + path("x.png") + "'",
                                  "sheet '" + in + "' -o '" + path("sheets") + "' --no-progress"}) {
    const auto run = cli(args);
    EXPECT_EQ(run.code, 0) << args << "\n" << run.out;  // the shape is right: drawn, with the warning
    EXPECT_TRUE(has(run.out, "warning")) << args << "\n" << run.out;
    EXPECT_TRUE(has(run.out, "no PALETTE_DATA")) << args << "\n" << run.out;
  }
}

TEST_F(Hostile, NonFinitePosesAreNotDrawnAndDoNotGrowTheFitCanvas) {
  core::Model nan = one_voxel();
  nan.objects[0].anim.matrix[0][4] = std::nanf("");
  const std::string in = write("nan.cvr", bytes_of(nan));
  auto run = cli("render '" + in + "' -o '" + path("nan.png") + "' --fit --indexed");
  EXPECT_EQ(run.code, 1) << run.out;
  EXPECT_TRUE(has(run.out, "non-finite")) << run.out;
  EXPECT_TRUE(has(run.out, "nothing to draw")) << run.out;
  run = cli("render '" + in + "' -o '" + path("nan.png") + "' --fit --indexed --allow-empty");
  ASSERT_EQ(run.code, 0) << run.out;
  const std::string ok_in = write("ok.cvr", bytes_of(one_voxel()));
  ASSERT_EQ(cli("render '" + ok_in + "' -o '" + path("ok.png") + "' --fit --indexed").code, 0);
  // --fit over nothing drawable is the game's cell, as for the one-voxel model (was 4227 px).
  EXPECT_EQ(png_width(path("nan.png")), png_width(path("ok.png")));
  EXPECT_LT(png_width(path("nan.png")), 512u);
}

TEST_F(Hostile, AnEmptyFactionTemplateIsAnError) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no real game files (set CVRSPLAT_SMAC or ../shared/testdata/smac)";
  // The game folder by links, with VBP.cvr replaced by an 8-byte file.
  const std::string game = subdir("game");
  for (const auto& e : fs::directory_iterator(smac)) {
    std::string low = e.path().filename().string();
    for (char& ch : low) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    if (low != "vbp.cvr") fs::create_symlink(fs::absolute(e.path()), fs::path(game) / e.path().filename());
  }
  write("game/VBP.cvr", test::chunk(core::kTagFile, {}));
  auto data = units::load_unit_data(game);
  ASSERT_FALSE(data.ok());
  EXPECT_TRUE(has(data.error().to_string(), "VBP.cvr")) << data.error().to_string();
  EXPECT_EQ(data.error().kind, core::ErrorKind::not_found);
  EXPECT_TRUE(has(data.error().message, "no PALETTE_DATA")) << data.error().to_string();
}
