// Limits and input safety of the tool as a whole: sizes, encodings,
// arguments, input safety, FRAME_COUNTER width. Every hostile input is built here in code:
// objects far apart, a FRAME_COUNTER near 2³², names and file names that are
// not UTF-8, a job that throws. Memory is asserted by counting every
// allocation of this test binary, never by time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/cvr_read.h"
#include "core/cvr_write.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "render/render.h"
#include "sheet/batch.h"
#include "sheet/sheet.h"
#include "tests/alloc_counter.h"
#include "tests/golden_inputs.h"
#include "tests/testutil.h"

using namespace cvrsplat;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr uint64_t kMiB = 1 << 20;

// Bytes allocated while FN runs.
template <class Fn>
uint64_t allocated_by(Fn&& fn) {
  const uint64_t before = test::allocated_bytes();
  fn();
  return test::allocated_bytes() - before;
}

// The golden cube as a reader gives it (the import leaves the chains to the writer).
core::Model cube() {
  for (auto& g : test::golden_inputs())
    if (g.file == "cube.cvr") {
      auto bytes = core::write_cvr(g.model);
      if (!bytes) throw std::runtime_error(bytes.error().to_string());
      auto m = core::read_cvr(*bytes, "cube.cvr");
      if (!m) throw std::runtime_error(m.error().to_string());
      return std::move(m).value();
    }
  throw std::runtime_error("no cube among the golden inputs");
}

// The cube twice: one copy at the origin, one at (DX, 0, DZ) scene units
// (location tracks of one frame), the shape of "two objects with distant
// locations". At the default zoom 1 px is about 14 units.
core::Model far_apart(float dx, float dz) {
  core::Model m = cube();
  m.objects.push_back(m.objects[0]);
  m.objects[1].name = "far";
  m.frames = 1;
  m.declared_objects = 2;
  for (size_t i = 0; i < 2; ++i) {
    core::Object& o = m.objects[i];
    o.has_animation = true;
    o.anim.flags = {0};
    o.anim.location = {i ? core::Vec3f{dx, 0, dz} : core::Vec3f{0, 0, 0}};
    o.anim.matrix = {core::Mat3f{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  }
  return m;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

// ---- class 3: canvas and sheet sizes ---------------------------------------

// 10⁶ units apart vertically: every view is 8,000+ px tall (the extent's
// clamp), so 8 rows make a 65,553 px grid. The first view proves it, before
// it is drawn: the error names the size and --max-size, and almost nothing
// was allocated (the unguarded run took 6.3 GB).
TEST(Limits, FarApartObjectsFailTheGridSheetBeforeAllocating) {
  const core::Model m = far_apart(0, 1e6f);
  const render::Scene scene = render::Scene::of(m);
  sheet::SheetSpec spec;
  core::Result<sheet::Sheet> s = core::Error{};
  const uint64_t used = allocated_by([&] { s = sheet::make_sheet(scene, spec); });
  ASSERT_FALSE(s.ok());
  const std::string e = s.error().to_string();
  EXPECT_EQ(s.error().kind, core::ErrorKind::limit);
  EXPECT_TRUE(has(e, "--max-size") && has(e, "16384")) << e;
  EXPECT_LT(used, 8 * kMiB) << e;
}

// Packed: each trimmed cell is checked alone and their total area against
// the limit as views are drawn, so what is drawn before the refusal stays
// within a few bytes per pixel of the limit's area.
TEST(Limits, FarApartObjectsFailThePackedSheetWithinTheLimitsArea) {
  // Views over 8,000 px a side against 4,096 (one cell is too wide), and
  // views of about 1,500 px against 2,048 (two cells exceed the area).
  for (auto [apart, max_size] : {std::pair{1e6f, 4096}, std::pair{21000.f, 2048}}) {
    const core::Model m = far_apart(apart, apart);
    const render::Scene scene = render::Scene::of(m);
    sheet::SheetSpec spec;
    spec.layout = sheet::SheetLayout::packed;
    spec.max_size = max_size;
    core::Result<sheet::Sheet> s = core::Error{};
    const uint64_t used = allocated_by([&] { s = sheet::make_sheet(scene, spec); });
    ASSERT_FALSE(s.ok()) << max_size;
    const std::string e = s.error().to_string();
    EXPECT_EQ(s.error().kind, core::ErrorKind::limit);
    std::printf("%d: %s (%.1f MiB allocated)\n", max_size, e.c_str(), double(used) / kMiB);
    EXPECT_TRUE(has(e, "--max-size") && has(e, std::to_string(max_size))) << e;
    // A drawn view keeps index, coverage and RGBA (6 B/px) and drew with
    // depth (2 B/px): 8 B per pixel of the area admitted, plus the views' setup.
    EXPECT_LT(used, 8 * uint64_t(max_size) * max_size + 8 * kMiB) << max_size << ": " << e;
  }
}

// The limit is exact: a sheet whose larger side is N renders with
// max_size = N and is refused with N − 1, in both layouts, and what renders
// is the sheet of no limit at all.
TEST(Limits, TheSheetLimitIsExact) {
  const core::Model m = far_apart(3000, 2000);  // a few hundred px apart
  const render::Scene scene = render::Scene::of(m);
  for (auto layout : {sheet::SheetLayout::grid, sheet::SheetLayout::packed}) {
    sheet::SheetSpec spec;
    spec.layout = layout;
    spec.composite = true;
    auto full = sheet::make_sheet(scene, spec);
    ASSERT_TRUE(full.ok()) << full.error().to_string();
    const int side = std::max(full->width, full->height);
    ASSERT_GT(side, 300);
    spec.max_size = side;
    auto at = sheet::make_sheet(scene, spec);
    ASSERT_TRUE(at.ok()) << at.error().to_string();
    EXPECT_EQ(at->width, full->width);
    EXPECT_EQ(at->height, full->height);
    EXPECT_TRUE(at->composite == full->composite);
    spec.max_size = side - 1;
    auto over = sheet::make_sheet(scene, spec);
    ASSERT_FALSE(over.ok());
    EXPECT_EQ(over.error().kind, core::ErrorKind::limit);
    EXPECT_TRUE(has(over.error().message, std::to_string(side - 1))) << over.error().message;
  }
}

// `render --canvas 100000,100000,0,0` took 9.6 GB and aborted: the canvas is
// refused by size before a pixel exists; --fit's canvas is judged the same way.
TEST(Limits, CanvasOverTheLimitIsRefusedBeforeAllocating) {
  const core::Model m = far_apart(1e6f, 1e6f);
  const render::Scene scene = render::Scene::of(m);
  render::PreparedView scratch;
  render::ViewSpec spec;
  spec.canvas = render::Canvas{100000, 100000, 0, 0};
  core::Result<render::Canvas> c = core::Error{};
  uint64_t used = allocated_by([&] { c = render::resolve_canvas_within(scene, spec, 16384, scratch); });
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().kind, core::ErrorKind::limit);
  EXPECT_TRUE(has(c.error().message, "100000x100000") && has(c.error().message, "--max-size"))
      << c.error().message;
  EXPECT_LT(used, 1 * kMiB);

  spec.canvas.reset();
  spec.fit = true;
  used = allocated_by([&] { c = render::resolve_canvas_within(scene, spec, 4096, scratch); });
  ASSERT_FALSE(c.ok());  // the fit of objects 10⁶ units apart is 8,000+ px a side
  EXPECT_LT(used, 8 * kMiB);
  auto fits = render::resolve_canvas_within(scene, spec, 16384, scratch);
  ASSERT_TRUE(fits.ok()) << fits.error().message;
  EXPECT_EQ(*fits, render::resolve_canvas(scene, spec, scratch));
}

// ---- FRAME_COUNTER's width and the frame limit -----------

// A FRAME_COUNTER above INT_MAX was read as a negative count. It keeps its
// width: the scene has that many frames, a sheet of them is refused by the
// frame-column limit before its frame list exists, and views wrap the frame
// modulo the full count.
TEST(Limits, FrameCounterKeepsItsWidthAndSheetsRefuseItBeforeAllocating) {
  core::Model m = cube();
  m.frames = 0xFFFFFFF0u;
  const render::Scene scene = render::Scene::of(m);
  EXPECT_EQ(render::scene_frames(scene), int64_t(0xFFFFFFF0u));
  sheet::SheetSpec spec;
  core::Result<std::unique_ptr<sheet::SheetBuilder>> b = core::Error{};
  const uint64_t used = allocated_by([&] { b = sheet::SheetBuilder::make(scene, spec); });
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().kind, core::ErrorKind::limit);
  EXPECT_TRUE(has(b.error().message, "4294967280 frames")) << b.error().message;
  EXPECT_LT(used, 64 * 1024);
  // A frame range within the limit is a sheet as usual.
  spec.first_frame = 4;
  spec.last_frame = 5;
  auto ranged = sheet::make_sheet(scene, spec);
  ASSERT_TRUE(ranged.ok()) << ranged.error().to_string();
  EXPECT_EQ(ranged->frames, (std::vector<int>{4, 5}));
}

// --fit unions the extent over every pose: with a 4 G FRAME_COUNTER whose
// tracks are two frames long, that is frames 0..2 (two poses and the
// untransformed one), the same canvas as a counter of 3.
TEST(Limits, FitOfAHugeFrameCounterVisitsEachPoseOnce) {
  core::Model m = far_apart(3000, 0);
  m.frames = 2;
  for (core::Object& o : m.objects) {
    o.anim.flags.resize(2, 0);
    o.anim.location.resize(2, o.anim.location[0]);
    o.anim.matrix.resize(2, o.anim.matrix[0]);
  }
  m.objects[1].anim.location[1] = core::Vec3f{-3000, 0, 500};
  render::ViewSpec spec;
  spec.fit = true;
  render::PreparedView scratch;
  m.frames = 3;
  const render::Canvas three = render::resolve_canvas(render::Scene::of(m), spec, scratch);
  m.frames = 0xFFFFFFFFu;
  const render::Canvas huge = render::resolve_canvas(render::Scene::of(m), spec, scratch);
  EXPECT_EQ(huge, three);
}

// ---- class 13: facings given twice ------------------------------------------

TEST(Limits, DuplicateFacingsAreRefused) {
  const core::Model m = cube();
  sheet::SheetSpec spec;
  spec.facings = {0, 0, 1};
  auto b = sheet::SheetBuilder::make(render::Scene::of(m), spec);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().kind, core::ErrorKind::usage);
  EXPECT_TRUE(has(b.error().message, "facing 0 is given twice")) << b.error().message;
  spec.facings = {0, 9};
  EXPECT_FALSE(sheet::SheetBuilder::make(render::Scene::of(m), spec).ok());
}

// ---- class 4: encodings -------------------------------------------------------

// valid_utf8 follows the replacement nlohmann's dump applies (one U+FFFD
// per maximal invalid subpart), so JSON and terminal show the same text.
TEST(Text, ValidUtf8AgreesWithTheJsonReplacement) {
  const std::vector<std::string> cases = {
      "plain",           "caf\xe9",       "\xc3\xa9t\xc3\xa9",  "\x80",         "\xbf\xbf",
      "\xc0\x80",        "\xc1\xbf",      "\xe0\x80\x80",       "\xe0\xa0",     "\xed\xa0\x80",
      "\xef\xbf\xbd",    "\xf0\x8f\xbf",  "\xf0\x9f\x98\x80",   "\xf0\x9f\x98", "\xf4\x90\x80\x80",
      "\xf5\x80",        "\xff\xfe",      "a\xe2\x82",          "\xe2\x82z",    std::string("nul\0x", 5),
  };
  for (const std::string& s : cases) {
    const std::string v = core::valid_utf8(s);
    EXPECT_NO_THROW((void)json(v).dump()) << "valid_utf8 left invalid bytes in case " << json(v).dump(-1, ' ', true, json::error_handler_t::replace);
    EXPECT_EQ(io::json_text(json(s)), json(v).dump()) << io::json_text(json(s), -1);
  }
  EXPECT_EQ(core::valid_utf8("caf\xe9!"), "caf\xef\xbf\xbd!");
  EXPECT_EQ(core::valid_utf8("\xe0\xa0"), "\xef\xbf\xbd");      // one truncated sequence, one U+FFFD
  EXPECT_EQ(core::valid_utf8("\xc0\x80"), "\xef\xbf\xbd\xef\xbf\xbd");  // overlong: two bytes, two
}

TEST(Text, PrintableEscapesControlCharacters) {
  EXPECT_EQ(core::printable("a\x01" "b\nc\td\x7f" "e\x1b[31m"), "a\\x01b\\nc\\td\\x7fe\\x1b[31m");
  EXPECT_EQ(core::printable("\xc2\x85"), "\\x85");  // C1 NEL
  EXPECT_EQ(core::printable("\xc3\xa9 \xe2\x82\xac"), "\xc3\xa9 \xe2\x82\xac");
  EXPECT_EQ(core::printable("\xe9\n"), "\xef\xbf\xbd\\n");
  core::Error e;
  e.file = "caf\xe9\x1b.cvr";
  e.message = "bad\r";
  EXPECT_EQ(e.to_string(), "caf\xef\xbf\xbd\\x1b.cvr: bad\\r");
}

namespace {

// A job of one step whose stage STAGE throws; its label is not UTF-8.
class ThrowingJob final : public sheet::BatchJob {
 public:
  ThrowingJob(std::string label, int stage) : label_(std::move(label)), stage_(stage) {}
  std::string label() const override { return label_; }
  core::Result<int> open() override {
    if (stage_ == 0) throw std::runtime_error("open of \xff");
    return 1;
  }
  core::Status step(int) override {
    if (stage_ == 1) throw std::bad_alloc();
    return core::Ok{};
  }
  core::Result<std::vector<std::string>> close() override {
    if (stage_ == 2) throw std::runtime_error("close of caf\xe9");
    if (stage_ == 3) throw 42;
    return std::vector<std::string>{label_ + ".png"};
  }

 private:
  std::string label_;
  int stage_;
};

}  // namespace

// No exception crosses a job's boundary, whatever it carries: the batch
// reports each failing job (as valid text) and finishes every other one, and
// its progress lines stay valid JSON with a Latin-1 label.
TEST(Limits, ExceptionsStayInTheirJobAndLinesStayJson) {
  std::vector<std::unique_ptr<sheet::BatchJob>> jobs;
  for (int stage : {0, 4, 1, 2, 3, 4}) jobs.push_back(std::make_unique<ThrowingJob>("caf\xe9" + std::to_string(stage), stage));
  std::FILE* lines = std::tmpfile();
  std::FILE* errors = std::tmpfile();
  ASSERT_TRUE(lines && errors);
  sheet::BatchOptions o;
  o.jobs = 2;
  o.progress = sheet::Progress::lines;
  o.lines_out = lines;
  o.errors_out = errors;
  const sheet::BatchReport r = sheet::run_batch(jobs, o);
  EXPECT_EQ(r.ok, 2);
  EXPECT_EQ(r.failed, 4);
  EXPECT_EQ(r.exit_code(), 1);
  for (const auto& f : r.failures) EXPECT_NO_THROW((void)json(f.message).dump()) << f.label;
  auto slurp = [](std::FILE* f) {
    std::rewind(f);
    std::string s;
    for (int c; (c = std::fgetc(f)) != EOF;) s += char(c);
    std::fclose(f);
    return s;
  };
  std::istringstream in(slurp(lines));
  int n = 0;
  for (std::string line; std::getline(in, line); ++n) {
    const json j = json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << line;
    EXPECT_TRUE(has(j["file"].get<std::string>(), "caf\xef\xbf\xbd")) << line;
  }
  EXPECT_EQ(n, 6);
  const std::string err = slurp(errors);
  EXPECT_EQ(core::valid_utf8(err), err);
  EXPECT_TRUE(has(err, "internal error")) << err;
}

// ---- the CLI: the same classes end to end --------------------------------------

namespace {

class LimitsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cvrsplat_limits_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string f(const std::string& n) const { return (dir_ / n).string(); }
  // The path single-quoted for the shell (it may hold any byte but ').
  std::string q(const std::string& n) const {
    std::string s(1, '\'');  // appended, not "'" + …: GCC 12 warns falsely (-Wrestrict) on that
    s += f(n);
    s += '\'';
    return s;
  }
  void save(const core::Model& m, const std::string& name) const {
    auto bytes = core::write_cvr(m);
    ASSERT_TRUE(bytes.ok()) << name;
    ASSERT_TRUE(io::write_file_atomic(f(name), *bytes).ok()) << name;
  }
  static test::CommandRun cli(const std::string& args) {
    // Appended, not `std::string(EXE) + " " + args`: GCC 12 at -O3 sees a false
    // -Warray-bounds in that temporary's move (with the tests' precompiled header).
    std::string command = CVRSPLAT_EXE;
    command += ' ';
    command += args;
    return test::run_command(command);
  }
  // `sheet ARGS c.cvr -o out` of the cube: exit CODE, the output saying SAID.
  void sheet_of_cube(const std::string& args, int code, const std::string& said) {
    save(cube(), "c.cvr");
    const auto r = cli("sheet " + args + " " + q("c.cvr") + " -o " + q("out"));
    EXPECT_EQ(r.code, code) << r.out;
    EXPECT_NE(r.out.find(said), std::string::npos) << r.out;
  }
  fs::path dir_;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

// Names that are not UTF-8, with escape sequences: `info --json` gives valid
// JSON (it aborted), `info` shows them with the controls escaped.
TEST_F(LimitsCli, InfoShowsHostileNamesAsValidText) {
  core::Model m = cube();
  m.objects[0].name = "\xff\xfe\x01obj\x1b[31m";
  m.db_name = "caf\xe9";
  save(m, "names.cvr");
  const auto j = cli("info --json " + q("names.cvr"));
  ASSERT_EQ(j.code, 0) << j.out;
  const json doc = json::parse(j.out, nullptr, false);
  ASSERT_FALSE(doc.is_discarded()) << j.out;
  EXPECT_EQ(doc["objects"][0]["name"], "\xef\xbf\xbd\xef\xbf\xbd\x01obj\x1b[31m");
  EXPECT_EQ(doc["db_name"], "caf\xef\xbf\xbd");
  const auto t = cli("info " + q("names.cvr"));
  ASSERT_EQ(t.code, 0) << t.out;
  EXPECT_EQ(core::valid_utf8(t.out), t.out);
  EXPECT_FALSE(has(t.out, "\x1b")) << t.out;
  EXPECT_TRUE(has(t.out, "\\x01obj\\x1b[31m")) << t.out;
}

// A Latin-1 file name among others with --progress: every sheet is written
// with its JSON (the file names and the JSON agree on U+FFFD), every
// progress line is JSON, and the later files are processed.
TEST_F(LimitsCli, LatinOneFileNamesMakeWholeSheets) {
  save(cube(), "caf\xe9.cvr");
  save(cube(), "plain.cvr");
  const auto r = cli("sheet --progress -j 1 " + q("caf\xe9.cvr") + " " + q("plain.cvr") + " -o " + q("out"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const std::string name : {"caf\xef\xbf\xbd", "plain"}) {
    ASSERT_TRUE(fs::exists(f("out/" + name + ".png"))) << name;
    const json meta = json::parse(read_text(f("out/" + name + ".json")), nullptr, false);
    ASSERT_FALSE(meta.is_discarded()) << name;
    EXPECT_EQ(meta["meta"]["image"], name + ".png");
  }
  int lines = 0;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '{') {
      ++lines;
      EXPECT_FALSE(json::parse(line, nullptr, false).is_discarded()) << line;
    }
  EXPECT_EQ(lines, 2) << r.out;
}

// Far-apart objects in a batch: that job fails naming the size and
// --max-size, writes nothing, and the next file's sheet is written.
TEST_F(LimitsCli, FarApartObjectsFailTheirJobAlone) {
  save(far_apart(0, 1e6f), "far.cvr");
  save(cube(), "near.cvr");
  const auto r = cli("sheet " + q("far.cvr") + " " + q("near.cvr") + " -o " + q("out"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "far.cvr") && has(r.out, "--max-size")) << r.out;
  EXPECT_FALSE(fs::exists(f("out/far.png")));
  EXPECT_FALSE(fs::exists(f("out/far.json")));
  EXPECT_TRUE(fs::exists(f("out/near.json")));
  const auto big = cli("sheet " + q("far.cvr") + " --max-size 70000 -o " + q("out"));
  EXPECT_EQ(big.code, 2) << big.out;  // the option's own range: 32768
}

TEST_F(LimitsCli, RenderRefusesACanvasOverTheLimit) {
  save(cube(), "c.cvr");
  const auto r = cli("render " + q("c.cvr") + " -o " + q("c.png") + " --canvas 100000,100000,0,0");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "100000x100000") && has(r.out, "--max-size")) << r.out;
  EXPECT_FALSE(fs::exists(f("c.png")));
  const auto small = cli("render " + q("c.cvr") + " -o " + q("c.png") + " --canvas 64,64,32,40 --max-size 64");
  EXPECT_EQ(small.code, 0) << small.out;
  const auto nan = cli("render " + q("c.cvr") + " -o " + q("c.png") + " --canvas 1e12,10,0,0");
  EXPECT_EQ(nan.code, 2) << nan.out;
}

// Class 12: -j 100000 aborted creating threads; it is clamped to the cores, said so.
TEST_F(LimitsCli, JobsAreClampedToTheCores) {
  sheet_of_cube("-j 100000", 0, "-j 100000: using the");
  EXPECT_TRUE(fs::exists(f("out/c.json")));
}

// Class 13: the PNG had a row per facing given, the JSON one per distinct facing.
TEST_F(LimitsCli, DuplicateFacingsAreAUsageError) {
  sheet_of_cube("--facings 0,0,1", 2, "distinct");
  EXPECT_FALSE(fs::exists(f("out/c.png")));
}

// Class 14: convert never rewrites its input (by name, symlink or hard link)
// and writes only .cvr names.
TEST_F(LimitsCli, ConvertRefusesItsInputAndForeignExtensions) {
  save(cube(), "same.cvr");
  const std::string before = read_text(f("same.cvr"));
  fs::create_symlink(f("same.cvr"), f("link.cvr"));
  fs::create_hard_link(f("same.cvr"), f("hard.cvr"));
  for (const char* out : {"same.cvr", "link.cvr", "hard.cvr", "./same.cvr"}) {
    const auto r = cli("convert --lods 2 " + q("same.cvr") + " " + q(out));
    EXPECT_EQ(r.code, 1) << out << ": " << r.out;
    EXPECT_TRUE(has(r.out, "refusing to overwrite the input")) << r.out;
  }
  EXPECT_EQ(read_text(f("same.cvr")), before);
  const auto png = cli("convert " + q("same.cvr") + " " + q("x.png"));
  EXPECT_EQ(png.code, 2) << png.out;
  EXPECT_TRUE(has(png.out, "must end in .cvr")) << png.out;
  EXPECT_FALSE(fs::exists(f("x.png")));
  const auto upper = cli("convert " + q("same.cvr") + " " + q("copy.CVR"));
  EXPECT_EQ(upper.code, 0) << upper.out;
}
