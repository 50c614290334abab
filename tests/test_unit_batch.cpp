// Unit sheets on the batch runner (units/unit_sheet_job.h): the same
// bytes on 1 and 3 threads with one shared ModelCache, and a unit with a
// missing file fails alone. Labelled "batch": .ci/test runs it under TSan.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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
    const fs::path out = fs::path(test::binary_dir()) / ("unit_batch_" + std::to_string(threads));
    fs::remove_all(out);
    fs::create_directories(out);
    sheet::SheetJobOptions opt;
    opt.out_dir = out.string();
    opt.spec.indexed = true;
    auto cache = std::make_shared<units::ModelCache>();
    std::vector<std::unique_ptr<sheet::BatchJob>> jobs;
    for (const auto& s : specs) jobs.push_back(units::make_unit_sheet_job(data.value(), cache, s, opt, true));
    sheet::BatchOptions bo;
    bo.jobs = threads;
    bo.progress = sheet::Progress::none;
    bo.quiet = true;
    const sheet::BatchReport r = sheet::run_batch(jobs, bo);
    EXPECT_EQ(r.ok, 9);
    EXPECT_EQ(r.failed, 9);
    for (const auto& fl : r.failures) EXPECT_NE(fl.message.find("VFL.cvr"), std::string::npos) << fl.message;
    std::vector<std::string> bytes;
    for (const auto& files : r.written)
      for (const auto& p : files) bytes.push_back(slurp(p));
    if (first.empty()) first = bytes;
    else EXPECT_TRUE(bytes == first) << "output differs between 1 and " << threads << " threads";
  }
  EXPECT_EQ(first.size(), 9u * 5u);  // sheet PNG, indexed PNG and their JSONs, unit JSON
}

}  // namespace
}  // namespace cvrsplat
