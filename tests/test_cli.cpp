// The CLI's common behaviour, the built binary end to end:
// help in words, help COMMAND, --version everywhere, info --json as one
// array / --jsonl with float32 in shortest form, errno reasons, sheet -r and
// its .vox hint. Game-folder behaviour of unit/units: test_unit_cli.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/testutil.h"

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;

test::CommandRun cli(const std::string& args) { return test::run_command(std::string(CVRSPLAT_EXE) + " " + args); }

// A golden input, quoted for the shell (appended, not chained with +: GCC 12's
// -Wrestrict misfires on "'" + string + …).
std::string golden(const std::string& name) {
  std::string q = "'";
  q.append(test::source_dir()).append("/golden/inputs/").append(name).append("'");
  return q;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(test::binary_dir()) / "test_cli_tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Cli, HelpShowsChoicesAsWords) {
  const auto h = cli("render --help");
  ASSERT_EQ(h.code, 0) << h.out;
  EXPECT_EQ(h.out.find("->"), std::string::npos) << h.out;
  EXPECT_EQ(h.out.find("} OR {"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("engine|flat|lambert"), std::string::npos) << h.out;
  const auto s = cli("help sheet");
  ASSERT_EQ(s.code, 0) << s.out;
  EXPECT_NE(s.out.find("--meta array|aseprite|hash"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("--recursive"), std::string::npos) << s.out;
  EXPECT_EQ(s.out, cli("sheet --help").out);
  const auto all = cli("help");
  ASSERT_EQ(all.code, 0);
  for (const char* c : {"info", "render", "sheet", "unit", "units", "convert", "gallery", "help"})
    EXPECT_NE(all.out.find(c), std::string::npos) << c;
  EXPECT_EQ(cli("help nosuchcommand").code, 2);
}

TEST(Cli, VersionOnEveryCommand) {
  const auto root = cli("--version");
  ASSERT_EQ(root.code, 0);
  ASSERT_FALSE(root.out.empty());
  for (const char* c : {"info", "render", "sheet", "dump", "diff", "unit", "units", "convert", "gallery"}) {
    const auto v = cli(std::string(c) + " --version");
    EXPECT_EQ(v.code, 0) << c << ": " << v.out;
    EXPECT_EQ(v.out, root.out) << c;
  }
}

TEST(Cli, InfoJsonIsOneDocument) {
  const auto one = cli("info --json " + golden("cube.cvr"));
  ASSERT_EQ(one.code, 0) << one.out;
  const auto j1 = nlohmann::json::parse(one.out);
  ASSERT_TRUE(j1.is_object());
  EXPECT_NE(one.out.find("\"version\": 10.1"), std::string::npos) << one.out;  // float32 10.1, shortest form
  EXPECT_EQ(one.out.find("10.1000003"), std::string::npos) << one.out;
  const auto two = cli("info --json " + golden("cube.cvr") + " " + golden("turret.cvr") + " /no/such.cvr");
  EXPECT_EQ(two.code, 1);
  // stderr is folded in: the error line first, then the array.
  const auto arr = nlohmann::json::parse(two.out.substr(two.out.find('[')));
  ASSERT_TRUE(arr.is_array());
  ASSERT_EQ(arr.size(), 3u);
  EXPECT_EQ(arr[0], j1);
  EXPECT_EQ(arr[1]["frames"], 8);
  EXPECT_NE(arr[2]["error"].get<std::string>().find("No such file or directory"), std::string::npos) << arr[2];
  const auto lines = cli("info --jsonl " + golden("cube.cvr") + " " + golden("turret.cvr"));
  ASSERT_EQ(lines.code, 0);
  std::istringstream in(lines.out);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) EXPECT_EQ(nlohmann::json::parse(line), arr[n++]);
  EXPECT_EQ(n, 2);
  EXPECT_EQ(cli("info --json --jsonl " + golden("cube.cvr")).code, 2);
}

TEST(Cli, ErrorsSayWhy) {
  const auto r = cli("info /no/such/file.cvr");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("cannot open: No such file or directory"), std::string::npos) << r.out;
}

TEST(Cli, SheetRecursiveAndVoxHint) {
  const fs::path in = temp_dir("tree_in"), out = temp_dir("tree_out");
  fs::create_directories(in / "a" / "b");
  fs::copy_file(test::source_dir() + "/golden/inputs/cube.cvr", in / "top.cvr");
  fs::copy_file(test::source_dir() + "/golden/inputs/sphere.cvr", in / "a" / "b" / "deep.cvr");
  const auto flat = cli("sheet '" + in.string() + "' -o '" + out.string() + "' --frames 0 --no-progress");
  ASSERT_EQ(flat.code, 0) << flat.out;
  EXPECT_TRUE(fs::exists(out / "top.png"));
  EXPECT_FALSE(fs::exists(out / "deep.png"));
  const auto deep = cli("sheet -r '" + in.string() + "' -o '" + out.string() + "' --frames 0 --no-progress");
  ASSERT_EQ(deep.code, 0) << deep.out;
  EXPECT_TRUE(fs::exists(out / "deep.png"));
  std::ofstream(in / "model.vox") << "VOX ";
  const auto vox = cli("sheet '" + (in / "model.vox").string() + "' -o '" + out.string() + "' --no-progress");
  EXPECT_EQ(vox.code, 1);
  EXPECT_NE(vox.out.find("cvrsplat convert " + (in / "model.vox").string() + " " + (in / "model.cvr").string()),
            std::string::npos)
      << vox.out;
}

}  // namespace
}  // namespace cvrsplat
