// Unit sheets on the batch runner (units/unit_sheet_job.h): the same
// bytes on 1 and 3 threads with one shared ModelCache, a unit with a
// missing file fails alone, and designs of one scene share its sheet
// (units/drawn_sheets.h) with the bytes of drawing each alone. Labelled
// "batch": .ci/test runs it under TSan.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/stage_stats.h"
#include "units/unit_catalogue.h"
#include "units/unit_sheet_job.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// SPECS' jobs run on THREADS workers with one ModelCache into OUT (made
// empty); BYTES: the files each job wrote, in job order.
struct UnitRun {
  sheet::BatchReport report;
  std::vector<std::vector<std::string>> bytes;
};
UnitRun run_units(const units::UnitData& data, const std::vector<units::UnitSpec>& specs, const fs::path& out,
                  int threads) {
  fs::remove_all(out);
  fs::create_directories(out);
  sheet::SheetJobOptions opt;
  opt.out_dir = out.string();
  opt.spec.indexed = true;
  auto cache = std::make_shared<units::ModelCache>();
  std::vector<std::unique_ptr<sheet::BatchJob>> jobs;
  for (const auto& s : specs) jobs.push_back(units::make_unit_sheet_job(data, cache, s, opt, true));
  sheet::BatchOptions bo;
  bo.jobs = threads;
  bo.progress = sheet::Progress::none;
  bo.quiet = true;
  UnitRun run{sheet::run_batch(jobs, bo), {}};
  for (const auto& files : run.report.written) {
    run.bytes.emplace_back();
    for (const auto& p : files) run.bytes.back().push_back(slurp(p));
  }
  return run;
}

TEST(UnitBatch, SameBytesOnAnyThreadCount) {
  if (test::smac_dir().empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  auto data = units::load_unit_data(test::smac_dir());
  ASSERT_TRUE(data) << data.error().to_string();
  units::CatalogueFilter f;
  f.chassis = {units::kSpeeder, units::kFoil};  // the foils lack VFL.cvr in the test data
  f.weapons = {1, 3, 16};
  f.reactors = {1};
  f.armours = {0, 2, 4};
  const auto specs = units::unit_catalogue(data->components, f);
  ASSERT_EQ(specs.size(), 18u);
  std::vector<std::string> first;
  for (int threads : {1, 3}) {
    const UnitRun run =
        run_units(*data, specs, fs::path(test::binary_dir()) / ("unit_batch_" + std::to_string(threads)), threads);
    const sheet::BatchReport& r = run.report;
    EXPECT_EQ(r.ok, 9);
    EXPECT_EQ(r.failed, 9);
    for (const auto& fl : r.failures) EXPECT_NE(fl.message.find("VFL.cvr"), std::string::npos) << fl.message;
    std::vector<std::string> bytes;
    for (const auto& files : run.bytes) bytes.insert(bytes.end(), files.begin(), files.end());
    if (first.empty()) first = bytes;
    else EXPECT_TRUE(bytes == first) << "output differs between 1 and " << threads << " threads";
  }
  EXPECT_EQ(first.size(), 9u * 5u);  // sheet PNG, indexed PNG and their JSONs, unit JSON
}

// A Speeder with the Probability Sheath draws what the one without armour
// draws (the sheath's overlay pass is not in sheets): the second design takes
// the first's sheet, and every file equals the one its design writes alone.
TEST(UnitBatch, DesignsOfOneSceneShareTheirSheet) {
  if (test::smac_dir().empty()) GTEST_SKIP() << "no ../shared/testdata/smac";
  auto data = units::load_unit_data(test::smac_dir());
  ASSERT_TRUE(data) << data.error().to_string();
  units::CatalogueFilter f;
  f.chassis = {units::kSpeeder};
  f.weapons = {1};
  f.reactors = {1};
  f.armours = {0, 5};
  const auto specs = units::unit_catalogue(data->components, f);
  ASSERT_EQ(specs.size(), 2u);
  const fs::path dir = fs::path(test::binary_dir()) / "unit_batch_shared";
  // Views copied in a run (the composer copies columns of repeated poses too).
  render::enable_stage_stats(true);
  long long views = 0;  // of the last run
  auto copied_in = [&](const std::vector<units::UnitSpec>& s, const std::string& name) {
    const uint64_t before = render::stage_totals().views_copied;
    UnitRun run = run_units(*data, s, dir / name, 1);
    EXPECT_EQ(run.report.failed, 0);
    views = run.report.views;
    return std::make_pair(std::move(run.bytes), render::stage_totals().views_copied - before);
  };
  const auto [together, copied] = copied_in(specs, "together");
  std::vector<std::vector<std::string>> alone;
  uint64_t copied_alone = 0;
  for (size_t i = 0; i < specs.size(); ++i) {
    auto [files, n] = copied_in({specs[i]}, "alone" + std::to_string(i));
    ASSERT_EQ(files.size(), 1u);
    alone.push_back(files[0]);
    if (i == 0) copied_alone = n;
  }
  render::enable_stage_stats(false);
  EXPECT_EQ(copied, copied_alone + uint64_t(views)) << "every view of the second design is a copy";
  ASSERT_EQ(together.size(), 2u);
  ASSERT_EQ(together[1].size(), 5u);
  EXPECT_EQ(together[0][0], together[1][0]);  // the same PNG
  EXPECT_NE(together[0][2], together[1][2]);  // JSONs of their own names
  for (size_t i = 0; i < specs.size(); ++i)
    EXPECT_TRUE(alone[i] == together[i]) << "design " << i << " differs from drawing it alone";
}

}  // namespace
}  // namespace cvrsplat
