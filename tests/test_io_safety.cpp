// Output safety against the built CLI: a full disk (a small tmpfs
// when this runs as root and mount works, else the file size limit, EFBIG)
// never replaces a good file and exits 1 naming the file and the errno text;
// kill -9 during `sheet -j2` never leaves a PNG beside a JSON of another run
// that verify_sheet_json accepts, and the next run removes the dead run's
// temporaries; a symlink planted at a temporary name is never followed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "sheet/sheet_meta.h"
#include "tests/png_check.h"
#include "tests/testutil.h"

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;

std::string exe() { return CVRSPLAT_EXE; }
std::string input(const std::string& name) { return test::source_dir() + "/golden/inputs/" + name; }

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Every regular file of DIR and its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out[e.path().filename().string()] = slurp(e.path());
  return out;
}

int temp_count(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) ++n;
  return n;
}

class Folder {
 public:
  explicit Folder(const std::string& tag) {
    path_ = fs::temp_directory_path() / ("cvrsplat_io_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Folder() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  // A tmpfs of KB kilobytes here; false when this process may not mount.
  bool mount_tmpfs(int kb) {
    const std::string opts = "size=" + std::to_string(kb) + "k,mode=0755";
    mounted_ = ::geteuid() == 0 && ::mount("tmpfs", path_.c_str(), "tmpfs", 0, opts.c_str()) == 0;
    return mounted_;
  }
  // Fills the filesystem: a filler file grows until write fails.
  void fill() {
    std::FILE* f = std::fopen((path_ / "filler").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::vector<char> block(4096, 'f');
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) {}
    std::fclose(f);
    f = std::fopen((path_ / "filler2").c_str(), "wb");  // the last partial block
    if (f) {
      while (std::fputc('f', f) != EOF && std::fflush(f) == 0) {}
      std::fclose(f);
    }
  }
  const fs::path& path() const { return path_; }
  std::string file(const std::string& n) const { return (path_ / n).string(); }

 private:
  fs::path path_;
  bool mounted_ = false;
};

// The CLI under a file size limit of KB kilobytes, SIGXFSZ ignored so that
// write(2) fails with EFBIG (what a full disk is to a writer).
test::CommandRun run_limited(int kb, const std::string& args) {
  return test::run_command("bash -c 'trap \"\" XFSZ; ulimit -f " + std::to_string(kb) + "; exec " +
                           exe() + " " + args + "'");
}

void expect_failure_names(const test::CommandRun& r, const std::string& file, const char* errno_text) {
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(file), std::string::npos) << "names " << file << ": " << r.out;
  EXPECT_NE(r.out.find(errno_text), std::string::npos) << "says " << errno_text << ": " << r.out;
}

// Class 8 on a real full disk: render (RGBA and --indexed) and sheet.
TEST(FullDisk, TmpfsKeepsEveryPreviousFile) {
  Folder d("tmpfs");
  if (!d.mount_tmpfs(512)) GTEST_SKIP() << "cannot mount a tmpfs here (not root?); FileSizeLimit covers the class";
  const std::string turret = input("turret.cvr");
  ASSERT_EQ(test::run_command(exe() + " render " + turret + " -o " + d.file("r.png")).code, 0);
  ASSERT_EQ(test::run_command(exe() + " render --indexed " + turret + " -o " + d.file("i.png")).code, 0);
  ASSERT_EQ(test::run_command(exe() + " sheet --no-progress --indexed --shadow " + turret + " -o " +
                              d.path().string()).code, 0);
  const auto before = snapshot(d.path());
  d.fill();
  const char* enospc = std::strerror(ENOSPC);
  expect_failure_names(test::run_command(exe() + " render --facing 3 " + turret + " -o " + d.file("r.png")),
                       d.file("r.png"), enospc);
  expect_failure_names(
      test::run_command(exe() + " render --indexed --facing 3 " + turret + " -o " + d.file("i.png")),
      d.file("i.png"), enospc);
  auto sheet = test::run_command(exe() + " sheet --no-progress --indexed --shadow --zoom 2 " + turret +
                                 " -o " + d.path().string());
  expect_failure_names(sheet, "turret.png", enospc);  // the first file, not the JSON
  fs::remove(d.path() / "filler");
  fs::remove(d.path() / "filler2");
  EXPECT_EQ(snapshot(d.path()), before);  // byte for byte, and no temporaries
  EXPECT_TRUE(sheet::verify_sheet_json(d.file("turret.json")).ok());
}

// Class 8 by the file size limit, in every writer: RGBA and indexed PNG,
// the sheet PNGs and the sheet JSON (the limit set between the sizes of the
// PNG and of its JSON, so the PNG fits and the JSON does not).
TEST(FullDisk, FileSizeLimitKeepsEveryPreviousFile) {
  Folder d("fsize");
  const std::string turret = input("turret.cvr");
  ASSERT_EQ(test::run_command(exe() + " render " + turret + " -o " + d.file("r.png")).code, 0);
  ASSERT_EQ(test::run_command(exe() + " render --indexed " + turret + " -o " + d.file("i.png")).code, 0);
  const std::string sheet_args = " sheet --no-progress --png-level 9 " + turret + " -o " + d.path().string();
  ASSERT_EQ(test::run_command(exe() + sheet_args).code, 0);
  const auto before = snapshot(d.path());
  const char* efbig = std::strerror(EFBIG);
  expect_failure_names(run_limited(0, "render --facing 3 " + turret + " -o " + d.file("r.png")),
                       d.file("r.png"), efbig);
  expect_failure_names(run_limited(0, "render --indexed --facing 3 " + turret + " -o " + d.file("i.png")),
                       d.file("i.png"), efbig);
  expect_failure_names(run_limited(0, sheet_args + " --zoom 2"), "turret.png", efbig);
  const size_t png = before.at("turret.png").size(), json = before.at("turret.json").size();
  ASSERT_LT(png + 2048, json) << "the JSON must be the larger file for this case";
  const int kb = int((png + 1023) / 1024) + 1;  // the PNG fits, the JSON does not
  ASSERT_LT(size_t(kb) * 1024, json);
  expect_failure_names(run_limited(kb, sheet_args + " --padding 3"), "turret.json", efbig);
  EXPECT_EQ(snapshot(d.path()), before);
}

// The options of run K: rows and zoom change the size of every file, so a
// PNG of one run never has the size a JSON of another names.
std::string run_options(int k) {
  static const char* const variants[] = {"--facings 0,2 --zoom 0", "--facings 0,2,4,6 --zoom 1",
                                         "--facings 1 --zoom 2"};
  return variants[k % 3];
}

// Class 9: kill -9 at random points of `sheet -j2` over every golden input,
// each run with other options. After each kill every JSON that
// verify_sheet_json accepts describes the PNG beside it (size and meta.image),
// and a mix the kill left is reported by it; the next complete run leaves
// every sheet verified and no temporary.
TEST(SheetCrash, KillNineNeverLeavesAnUndetectedMix) {
  Folder d("kill");
  const std::string inputs = test::source_dir() + "/golden/inputs";
  auto args = [&](int k) {
    return " sheet --no-progress -j2 --shadow --composite --indexed " + run_options(k) + " " + inputs +
           "/cube.cvr " + inputs + "/islands.cvr " + inputs + "/sphere.cvr " + inputs +
           "/sphere_lods.cvr " + inputs + "/turret.cvr -o " + d.path().string();
  };
  ASSERT_EQ(test::run_command(exe() + args(0)).code, 0);
  // How long a whole run takes, to spread the kills over it.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(test::run_command(exe() + args(1)).code, 0);
  const auto full_us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937 rng(12345);
  int kills = 0, temps_seen = 0, mixes_detected = 0;
  for (int k = 2; k < 2 + 16; ++k) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const std::string cmd = "exec " + exe() + args(k) + " >/dev/null 2>&1";
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(rng() % uint64_t(full_us + 1)));
    if (::kill(pid, SIGKILL) == 0) ++kills;
    ::waitpid(pid, nullptr, 0);
    temps_seen += temp_count(d.path());
    for (const auto& e : fs::directory_iterator(d.path())) {
      const std::string name = e.path().filename().string();
      if (e.path().extension() != ".json" || name[0] == '.') continue;
      auto verdict = sheet::verify_sheet_json(e.path().string());
      if (!verdict) {
        EXPECT_EQ(verdict.error().kind, core::ErrorKind::format) << verdict.error().to_string();
        EXPECT_NE(verdict.error().message.find("different runs"), std::string::npos)
            << name << ": " << verdict.error().to_string();
        ++mixes_detected;
        continue;
      }
      const auto doc = nlohmann::json::parse(slurp(e.path()));
      const std::string image = doc["meta"]["image"];
      auto png = test::read_png_rgba((d.path() / image).string());
      ASSERT_TRUE(png.ok()) << image;
      EXPECT_EQ(png->width(), doc["meta"]["size"]["w"].get<int>()) << name;
      EXPECT_EQ(png->height(), doc["meta"]["size"]["h"].get<int>()) << name;
    }
  }
  ASSERT_EQ(test::run_command(exe() + args(0)).code, 0);
  EXPECT_EQ(temp_count(d.path()), 0);  // the dead runs' temporaries are gone
  for (const auto& e : fs::directory_iterator(d.path())) {
    if (e.path().extension() == ".json") {
      EXPECT_TRUE(sheet::verify_sheet_json(e.path().string()).ok()) << e.path();
    }
  }
  std::printf("  %d kills, %d temporaries left by them, %d mixes detected by the hashes\n", kills,
              temps_seen, mixes_detected);
}

// Class 10: convert writes a fresh temporary (O_EXCL|O_NOFOLLOW), never the
// fixed OUT.tmp it used to, and follows no link planted there; a failed
// convert leaves no temporary; convert refuses to overwrite its input.
TEST(SafeTemps, ConvertFollowsNoPlantedLinkAndLeavesNoTemp) {
  Folder out("convert"), elsewhere("victim");
  const std::string victim = elsewhere.file("victim.txt");
  std::ofstream(victim) << "precious";
  const std::string target = out.file("x.cvr");
  fs::create_symlink(victim, target + ".tmp");
  auto ok = test::run_command(exe() + " convert " + input("cube.cvr") + " " + target);
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(slurp(victim), "precious");
  EXPECT_TRUE(fs::is_symlink(target + ".tmp"));
  EXPECT_EQ(test::run_command(exe() + " info " + target).code, 0);
  fs::remove(target + ".tmp");

  const std::string good = slurp(target);
  expect_failure_names(run_limited(0, "convert --lods 2 " + input("cube.cvr") + " " + target), target,
                       std::strerror(EFBIG));
  EXPECT_EQ(slurp(target), good);
  EXPECT_EQ(temp_count(out.path()), 0);

  auto self = test::run_command(exe() + " convert " + target + " " + target);
  EXPECT_EQ(self.code, 1) << self.out;
  EXPECT_NE(self.out.find("refusing to overwrite"), std::string::npos) << self.out;
  EXPECT_EQ(slurp(target), good);
}

}  // namespace
}  // namespace cvrsplat
