// The batch runner and `cvrsplat sheet` (sheet/batch.h, sheet/sheet_job.h,
// cli/cmd_sheet.cpp): failures never stop the others, bytes do not depend on
// --jobs, writes are whole or absent, inputs are never overwritten. Labelled
// "batch": .ci/test runs these under ThreadSanitizer too.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "sheet/batch.h"
#include "io/png_io.h"
#include "sheet/sheet_job.h"
#include "testutil.h"

extern char** environ;

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(test::binary_dir()) / "test_batch_tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> golden_files() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(test::source_dir()) / "golden/inputs"))
    if (e.path().extension() == ".cvr") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::map<std::string, std::string> dir_bytes(const fs::path& d) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(d)) out[e.path().filename().string()] = slurp(e.path());
  return out;
}

struct BatchRun {
  sheet::BatchReport report;
  std::string errors, lines;
};

// Runs sheet jobs for INPUTS into DIR, capturing errors and progress lines.
BatchRun run_jobs(const std::vector<sheet::SheetInput>& inputs, const sheet::SheetJobOptions& opt, int jobs) {
  std::vector<std::unique_ptr<sheet::BatchJob>> batch;
  for (const auto& in : inputs) batch.push_back(sheet::make_sheet_job(in, opt));
  sheet::BatchOptions bo;
  bo.jobs = jobs;
  bo.progress = sheet::Progress::lines;
  std::FILE* err = std::tmpfile();
  std::FILE* lines = std::tmpfile();
  bo.errors_out = err;
  bo.lines_out = lines;
  BatchRun r{sheet::run_batch(batch, bo), {}, {}};
  for (auto [f, s] : {std::pair{err, &r.errors}, std::pair{lines, &r.lines}}) {
    std::rewind(f);
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s->append(buf, n);
    std::fclose(f);
  }
  return r;
}

std::vector<sheet::SheetInput> inputs_of(const std::vector<std::string>& files) {
  std::vector<sheet::SheetInput> out;
  for (const auto& f : files) out.push_back(sheet::file_input(f, ""));
  return out;
}

sheet::SheetJobOptions options(const fs::path& out) {
  sheet::SheetJobOptions o;
  o.out_dir = out.string();
  return o;
}

TEST(Batch, RealFilesAndOneCorruptFile) {
  const std::string smac = test::smac_dir();
  if (smac.empty()) GTEST_SKIP() << "no real game files (set CVRSPLAT_SMAC)";
  // Six real files spread over the sorted list (small and large, animated
  // and animation-only) keep this fast, also under ThreadSanitizer.
  const std::vector<std::string> all = test::smac_cvr_files();
  ASSERT_GE(all.size(), 6u);
  std::vector<std::string> real;
  for (size_t i = 0; i < 6; ++i) real.push_back(all[i * (all.size() - 1) / 5]);
  const fs::path dir = temp_dir("real");
  const fs::path bad = dir / "corrupt.cvr";
  {
    std::string bytes = slurp(real[0]);
    bytes.resize(bytes.size() / 2);  // cut in half: its FILE size no longer matches
    std::ofstream(bad, std::ios::binary) << bytes;
  }
  std::vector<std::string> files;
  files.insert(files.end(), real.begin(), real.begin() + 3);
  files.push_back(bad.string());
  files.insert(files.end(), real.begin() + 3, real.end());
  sheet::SheetJobOptions opt = options(dir / "out");
  fs::create_directories(opt.out_dir);
  opt.spec.facings = {0, 3, 6};
  opt.spec.last_frame = 1;
  const BatchRun r = run_jobs(inputs_of(files), opt, 2);
  EXPECT_EQ(r.report.ok, 6);
  EXPECT_EQ(r.report.failed, 1);
  EXPECT_EQ(r.report.exit_code(), 1);
  ASSERT_EQ(r.report.failures.size(), 1u);
  EXPECT_EQ(r.report.failures[0].label, bad.string());
  EXPECT_EQ(r.report.failures[0].kind, "format");  // core::ErrorKind's name
  EXPECT_EQ(r.report.failures[0].stage, "input");
  EXPECT_NE(r.errors.find(bad.string()), std::string::npos) << r.errors;
  for (const auto& f : files) {
    const std::string stem = fs::path(f).stem().string();
    EXPECT_EQ(fs::exists(dir / "out" / (stem + ".png")), f != bad.string()) << f;
    EXPECT_EQ(fs::exists(dir / "out" / (stem + ".json")), f != bad.string()) << f;
  }
  // --progress: one JSON line per file, in any order.
  int ok_lines = 0, bad_lines = 0;
  size_t pos = 0;
  while (pos < r.lines.size()) {
    const size_t nl = r.lines.find('\n', pos);
    const auto j = nlohmann::json::parse(r.lines.substr(pos, nl - pos));
    ++(j["ok"].get<bool>() ? ok_lines : bad_lines);
    if (!j["ok"].get<bool>()) {
      EXPECT_EQ(j["kind"], "format") << j.dump();
      EXPECT_EQ(j["stage"], "input") << j.dump();
    }
    pos = nl + 1;
  }
  EXPECT_EQ(ok_lines, 6);
  EXPECT_EQ(bad_lines, 1);
}

TEST(Batch, BytesDoNotDependOnJobs) {
  const fs::path dir = temp_dir("jobs");
  std::map<std::string, std::string> first;
  for (int jobs : {1, 2}) {
    sheet::SheetJobOptions opt = options(dir / std::to_string(jobs));
    fs::create_directories(opt.out_dir);
    opt.spec.composite = true;
    opt.spec.indexed = true;
    opt.spec.layout = sheet::SheetLayout::packed;
    opt.spec.facings = {0, 1, 5};
    const BatchRun r = run_jobs(inputs_of(golden_files()), opt, jobs);
    ASSERT_EQ(r.report.failed, 0) << r.errors;
    const auto bytes = dir_bytes(opt.out_dir);
    EXPECT_EQ(bytes.size(), golden_files().size() * 8);  // 4 PNG layers, each with its JSON
    if (jobs == 1) first = bytes;
    else EXPECT_TRUE(bytes == first) << "--jobs 2 wrote other bytes than --jobs 1";
  }
}

TEST(Batch, OutputNamingAnInputIsRefused) {
  const fs::path dir = temp_dir("refuse");
  // A recipe called cube.json in the output folder would be overwritten by the sheet's JSON.
  const fs::path recipe = dir / "cube.json";
  const std::string text = R"({"parts": [{"file": ")" + golden_files()[0] + R"("}]})";
  std::ofstream(recipe) << text;
  auto in = sheet::read_recipe(recipe.string());
  ASSERT_TRUE(in.ok());
  const BatchRun r = run_jobs({*in}, options(dir), 1);
  EXPECT_EQ(r.report.failed, 1);
  ASSERT_EQ(r.report.failures.size(), 1u);
  EXPECT_EQ(r.report.failures[0].kind, "usage");
  EXPECT_EQ(r.report.failures[0].stage, "input");
  EXPECT_EQ(slurp(recipe), text) << "the input was overwritten";
  EXPECT_FALSE(fs::exists(dir / "cube.png"));
}

TEST(Batch, UnwritableFolderNamesThePath) {
  const fs::path dir = temp_dir("unwritable");
  std::ofstream(dir / "file") << "x";
  const fs::path out = dir / "file" / "sub";  // a folder under a regular file
  const BatchRun r = run_jobs(inputs_of({golden_files()[0]}), options(out), 1);
  ASSERT_EQ(r.report.failed, 1);
  EXPECT_NE(r.report.failures[0].message.find(out.string()), std::string::npos)
      << r.report.failures[0].message;
  EXPECT_EQ(r.report.failures[0].kind, "io");
  EXPECT_EQ(r.report.failures[0].stage, "output");
}

// The command: an output folder it cannot create is exit 1 naming it; usage errors are 2.
TEST(Batch, CommandExitCodes) {
  const fs::path dir = temp_dir("cli");
  std::ofstream(dir / "file") << "x";
  const std::string exe = std::string(CVRSPLAT_EXE) + " sheet " + golden_files()[0];
  const auto bad_dir = test::run_command(exe + " -o " + (dir / "file" / "sub").string());
  EXPECT_EQ(bad_dir.code, 1);
  EXPECT_NE(bad_dir.out.find((dir / "file" / "sub").string()), std::string::npos) << bad_dir.out;
  EXPECT_EQ(test::run_command(exe + " -o " + dir.string() + " --frames 3-1").code, 2);
  EXPECT_EQ(test::run_command(exe + " -o " + dir.string() + " --facings 0,9").code, 2);
  const auto ok = test::run_command(exe + " -o " + (dir / "out").string() + " --meta array --progress");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("\"ok\":true"), std::string::npos) << ok.out;
  std::ifstream in(dir / "out" / "cube.json");
  EXPECT_TRUE(nlohmann::json::parse(in)["frames"].is_array());
}

// Fuzz finding: a file declaring 67,174,400 frames asked for a sheet of as
// many columns (gigabytes before the first view). It is refused by name, at
// once, and a frame range within the limit works.
TEST(Batch, SheetOfTooManyFramesIsRefused) {
  const fs::path dir = temp_dir("frames");
  const std::string seed = test::source_dir() + "/fuzz/seeds/render_fit_67m_frames.cvr";
  const std::string exe = std::string(CVRSPLAT_EXE) + " sheet " + seed + " -o " + dir.string();
  const auto refused = test::run_command(exe);
  EXPECT_EQ(refused.code, 1) << refused.out;
  EXPECT_NE(refused.out.find("67174400 frame columns"), std::string::npos) << refused.out;
  EXPECT_TRUE(fs::is_empty(dir));
  const auto ok = test::run_command(exe + " --frames 0-2");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

TEST(Batch, FailedWriteKeepsThePreviousFile) {
  const fs::path dir = temp_dir("failed_write");
  sheet::SheetJobOptions opt = options(dir);
  opt.spec.shadow = true;
  const std::string cube = golden_files()[0];
  ASSERT_EQ(run_jobs(inputs_of({cube}), opt, 1).report.ok, 1);
  const auto before = dir_bytes(dir);
  // The shadow PNG's place is taken by a folder: its rename fails.
  fs::remove(dir / "cube_shadow.png");
  fs::create_directory(dir / "cube_shadow.png");
  opt.spec.view.light_model = render::LightModel::flat;
  const BatchRun r = run_jobs(inputs_of({cube}), opt, 1);
  EXPECT_EQ(r.report.failed, 1);
  EXPECT_NE(r.errors.find("cube_shadow.png"), std::string::npos) << r.errors;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_NE(n[0], '.') << "temporary file left: " << n;
    if (n == "cube_shadow.json") {
      EXPECT_EQ(slurp(e.path()), before.at(n)) << "touched " << n;
    }
  }
}

// `cvrsplat sheet` interrupted by SIGINT: files are whole (equal to a full
// run's) or absent, no temporary file stays, the exit code says so.
TEST(Batch, InterruptedRunLeavesOnlyWholeFiles) {
  const fs::path dir = temp_dir("interrupt");
  std::vector<std::string> args = {CVRSPLAT_EXE, "sheet", "-o", "", "--zoom", "24",
                                   "--composite", "--png-level", "9", "--jobs", "2"};
  for (int i = 0; i < 2; ++i)
    for (const auto& f : golden_files()) {
      // Copies under other names make the run long enough to interrupt.
      std::string name = fs::path(f).filename().string();
      name.insert(0, 1, char('a' + i));
      const fs::path copy = dir / name;
      fs::copy_file(f, copy);
      args.push_back(copy.string());
    }
  auto spawn = [&](const fs::path& out, int delay_ms) {
    std::vector<std::string> a = args;
    a[3] = out.string();
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    if (delay_ms >= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      kill(pid, SIGINT);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  };
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(spawn(dir / "full", -1), 0);
  const double full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto full = dir_bytes(dir / "full");
  int interrupted = 0;
  // Interrupt at fractions of the full run's time (start-up included).
  for (double f : {0.6, 0.85}) {
    const int delay = int(full_s * 1000 * f);
    const fs::path out = dir / "cut" / std::to_string(delay);
    const int code = spawn(out, delay);
    // 130: stopped cleanly; 0: finished first; −SIGINT: signalled before the
    // run installed its handler, so before any output was written.
    EXPECT_TRUE(code == 130 || code == 0 || code == -SIGINT) << "exit " << code;
    interrupted += code == 130;
    if (!fs::exists(out)) continue;
    for (const auto& [name, bytes] : dir_bytes(out)) {
      ASSERT_NE(name[0], '.') << "temporary file left: " << name;
      ASSERT_TRUE(full.count(name)) << name;
      EXPECT_TRUE(bytes == full.at(name)) << name << " is not whole";
    }
  }
  std::printf("full run %.2f s; interrupted %d of 2 runs\n", full_s, interrupted);
}

}  // namespace
}  // namespace cvrsplat
