// Standard input and output, the built binary end to end (docs/render.md,
// "Standard input and output"): `render -o -` writes exactly the file's PNG
// bytes, `-` reads a model from stdin (a pipe, not a seekable file) as the
// path would, a stream longer than allowed is refused without being read to
// its end (the generator counts what it could write), a closed pipe or a
// full device on stdout is exit 1 with the reason, and --quiet leaves stderr
// empty on success while errors still print. core::read_stream's cap is
// checked on a pipe with a small cap, by allocation count.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "core/file_read.h"
#include "tests/alloc_counter.h"
#include "tests/testutil.h"

extern char** environ;

namespace cvrsplat {
namespace {

namespace fs = std::filesystem;

std::string golden(const std::string& name) { return test::source_dir() + "/golden/inputs/" + name; }

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(test::binary_dir()) / "test_stdio_tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct CliRun {
  int code = -1;
  std::string out, err;  // stdout (when captured) and stderr
};

// Runs the CLI with ARGS: stdin from IN_FD (-1: /dev/null), stdout to OUT_FD
// (-1: captured in a file under DIR), stderr captured. No shell in between.
CliRun run_cli(const std::vector<std::string>& args, const fs::path& dir, int in_fd = -1, int out_fd = -1) {
  std::vector<std::string> argv_s = {CVRSPLAT_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  const fs::path out_path = dir / "stdout.bin", err_path = dir / "stderr.txt";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (in_fd >= 0) posix_spawn_file_actions_adddup2(&fa, in_fd, 0);
  else posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  if (out_fd >= 0) posix_spawn_file_actions_adddup2(&fa, out_fd, 1);
  else posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // SIGPIPE at its default in the child, whatever this process set (an
  // ignored signal is inherited): the CLI must ignore it itself.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t dfl;
  sigemptyset(&dfl);
  sigaddset(&dfl, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &dfl);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  CliRun r;
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) return r;
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (out_fd < 0) r.out = slurp(out_path);
  r.err = slurp(err_path);
  return r;
}

// A pipe whose write end a thread feeds: BYTES, then (ENDLESS) the byte 0x55
// until the reader goes away. written() is what the reader could have read.
class Feeder {
 public:
  Feeder(std::vector<uint8_t> bytes, bool endless) {
    std::signal(SIGPIPE, SIG_IGN);  // a reader that stops is EPIPE here, not a kill
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return;
    read_fd_ = fds[0];
    thread_ = std::thread([this, w = fds[1], bytes = std::move(bytes), endless] {
      auto put = [&](const uint8_t* p, size_t n) {
        while (n > 0) {
          const ssize_t k = ::write(w, p, n);
          if (k < 0 && errno == EINTR) continue;
          if (k <= 0) return false;
          written_ += uint64_t(k), p += k, n -= size_t(k);
        }
        return true;
      };
      bool open = put(bytes.data(), bytes.size());
      const std::vector<uint8_t> block(64 * 1024, 0x55);
      // Bounded so that a reader that never stops fails the test, not the machine.
      while (open && endless && written_ < (uint64_t(1) << 30)) open = put(block.data(), block.size());
      ::close(w);
    });
  }
  ~Feeder() { finish(); }
  int read_fd() const { return read_fd_; }
  // Closes our read end (the child has its own copy) and waits for the writer.
  uint64_t finish() {
    if (read_fd_ >= 0) ::close(read_fd_), read_fd_ = -1;
    if (thread_.joinable()) thread_.join();
    return written_;
  }

 private:
  int read_fd_ = -1;
  std::atomic<uint64_t> written_{0};
  std::thread thread_;
};

std::vector<uint8_t> file_bytes(const std::string& path) {
  const std::string s = slurp(path);
  return {s.begin(), s.end()};
}

TEST(Stdio, RenderToStdoutIsTheFilesBytes) {
  const fs::path d = temp_dir("stdout_png");
  for (const bool indexed : {false, true}) {
    std::vector<std::string> args = {"render", golden("turret.cvr"), "--facing", "3", "--frame", "2"};
    if (indexed) args.push_back("--indexed");
    auto to_file = args;
    to_file.insert(to_file.end(), {"-o", (d / "file.png").string()});
    const CliRun f = run_cli(to_file, d);
    ASSERT_EQ(f.code, 0) << f.err;
    auto to_stdout = args;
    to_stdout.insert(to_stdout.end(), {"-o", "-"});
    const CliRun s = run_cli(to_stdout, d);
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_EQ(s.err, "");
    const std::string png = slurp(d / "file.png");
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(s.out, png) << (indexed ? "indexed" : "rgba") << ": stdout must hold exactly the PNG";
  }
}

TEST(Stdio, RenderFromStdinEqualsThePath) {
  const fs::path d = temp_dir("stdin_cvr");
  const CliRun f = run_cli({"render", golden("turret.cvr"), "--zoom", "8", "-o", (d / "path.png").string()}, d);
  ASSERT_EQ(f.code, 0) << f.err;
  Feeder feed(file_bytes(golden("turret.cvr")), false);  // a pipe: no size, no seeking
  const CliRun s = run_cli({"render", "-", "--zoom", "8", "-o", (d / "stdin.png").string()}, d, feed.read_fd());
  feed.finish();
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(slurp(d / "stdin.png"), slurp(d / "path.png"));

  // info labels it <stdin>; convert tells a .vox from a .cvr by its first bytes.
  Feeder info_feed(file_bytes(golden("cube.cvr")), false);
  const CliRun i = run_cli({"info", "-"}, d, info_feed.read_fd());
  info_feed.finish();
  ASSERT_EQ(i.code, 0) << i.err;
  EXPECT_EQ(i.out.rfind("<stdin> CVRCHUNK_FILE", 0), 0u) << i.out;
  const std::string vox = (d / "turret.vox").string();
  ASSERT_EQ(run_cli({"convert", golden("turret.cvr"), vox, "-q"}, d).code, 0);
  Feeder vox_feed(file_bytes(vox), false);
  const CliRun c = run_cli({"convert", "-", (d / "from_stdin.cvr").string(), "--size", "40"}, d, vox_feed.read_fd());
  vox_feed.finish();
  ASSERT_EQ(c.code, 0) << c.err;
  ASSERT_EQ(run_cli({"convert", vox, (d / "from_path.cvr").string(), "--size", "40", "--name", "stdin"}, d).code, 0);
  EXPECT_EQ(slurp(d / "from_stdin.cvr"), slurp(d / "from_path.cvr"));
}

TEST(Stdio, StdinIsReadOnce) {
  const fs::path d = temp_dir("stdin_twice");
  Feeder feed(file_bytes(golden("turret.cvr")), false);
  const CliRun r = run_cli({"render", "-", "--anim", "-", "-o", (d / "x.png").string()}, d, feed.read_fd());
  feed.finish();
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("<stdin>: standard input is already read"), std::string::npos) << r.err;
}

TEST(Stdio, StdinPastItsFileChunkIsNotReadToTheEnd) {
  // A FILE header declaring 64 bytes, then an endless stream: refused after
  // byte 65, so the writer never gets far past the pipe's buffer.
  const fs::path d = temp_dir("stdin_endless");
  const std::vector<uint8_t> header = {'C', 'V', 'R', 0, 64, 0, 0, 0};
  Feeder feed(header, true);
  const CliRun r = run_cli({"render", "-", "-o", (d / "x.png").string()}, d, feed.read_fd());
  const uint64_t written = feed.finish();
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("<stdin>"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more data than the 64 bytes the FILE chunk declares"), std::string::npos) << r.err;
  EXPECT_LT(written, uint64_t(4) << 20) << "the CLI read on after the refusal";
  EXPECT_FALSE(fs::exists(d / "x.png"));
}

TEST(Stdio, ReadStreamStopsAtTheCap) {
  constexpr uint64_t kCap = 200'000;
  Feeder endless({}, true);
  const uint64_t before = test::allocated_bytes();
  auto r = core::read_stream(endless.read_fd(), core::kStdinLabel, kCap);
  const uint64_t allocated = test::allocated_bytes() - before;
  const uint64_t written = endless.finish();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, core::ErrorKind::limit);
  const std::string msg = r.error().to_string();
  EXPECT_NE(msg.find("<stdin>: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("over the limit of 200000 bytes"), std::string::npos) << msg;
  // The buffer grows with what arrives, clamped to cap + 1: never the stream.
  EXPECT_LT(allocated, 3 * kCap) << "allocated " << allocated;
  EXPECT_LT(written, kCap + (uint64_t(4) << 20));

  // A stream of exactly the cap is whole; one of cap + 1 is not.
  for (const uint64_t n : {kCap, kCap + 1}) {
    Feeder exact(std::vector<uint8_t>(size_t(n), 7), false);
    auto got = core::read_stream(exact.read_fd(), core::kStdinLabel, kCap);
    exact.finish();
    EXPECT_EQ(got.ok(), n == kCap) << n;
    if (got.ok()) {
      EXPECT_EQ(got->size(), kCap);
    }
  }
}

TEST(Stdio, StdoutErrorsExitOne) {
  const fs::path d = temp_dir("stdout_errors");
  int fds[2];
  ASSERT_EQ(::pipe2(fds, O_CLOEXEC), 0);
  ::close(fds[0]);  // nobody will read: the first write is EPIPE (or a SIGPIPE kill, code -1)
  const CliRun closed = run_cli({"render", golden("turret.cvr"), "-o", "-"}, d, -1, fds[1]);
  ::close(fds[1]);
  EXPECT_EQ(closed.code, 1) << closed.err;
  EXPECT_NE(closed.err.find("render: <stdout>: write: Broken pipe"), std::string::npos) << closed.err;

  const int full = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  if (full < 0) GTEST_SKIP() << "no /dev/full on this machine";
  const CliRun r = run_cli({"render", golden("turret.cvr"), "-o", "-"}, d, -1, full);
  ::close(full);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("<stdout>: write: No space left on device"), std::string::npos) << r.err;
}

// The commands that print through stdio (info, dump, units --list, diff's
// report) find a failed write only when stdout is flushed at exit: a full disk
// must still give exit 1 and a message, not a silently short result.
TEST(Stdio, PrintedResultsOnAFullDiskExitOne) {
  const fs::path d = temp_dir("stdout_full");
  const int full = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  if (full < 0) GTEST_SKIP() << "no /dev/full on this machine";
  for (const std::vector<std::string>& args : {std::vector<std::string>{"dump", golden("turret.cvr")},
                                               std::vector<std::string>{"info", "--json", golden("turret.cvr")},
                                               std::vector<std::string>{"info", golden("turret.cvr")}}) {
    const CliRun r = run_cli(args, d, -1, full);
    EXPECT_EQ(r.code, 1) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("cvrsplat " + args[0] + ": <stdout>: write: No space left on device"), std::string::npos)
        << r.err;
  }
  ::close(full);
  const CliRun ok = run_cli({"dump", golden("turret.cvr")}, d);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_FALSE(ok.out.empty());
}

TEST(Stdio, FolderCommandsRefuseStdout) {
  const fs::path d = temp_dir("refuse");
  const CliRun s = run_cli({"sheet", golden("cube.cvr"), "-o", "-"}, d);
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("-o takes a folder"), std::string::npos) << s.err;
  EXPECT_EQ(s.out, "");
  const CliRun u = run_cli({"unit", "--smac", d.string(), "--chassis", "x", "--weapon", "y", "-o", "-"}, d);
  EXPECT_EQ(u.code, 2) << u.err;
  const CliRun diff = run_cli({"diff", golden("cube.cvr"), golden("cube.cvr"), "-o", "-"}, d);
  EXPECT_EQ(diff.code, 2) << diff.err;
}

TEST(Stdio, QuietLeavesStderrEmptyButErrorsPrint) {
  const fs::path d = temp_dir("quiet");
  // A canvas that clips: render notes it on stderr, but not with -q.
  const std::vector<std::string> clip = {"render", golden("turret.cvr"), "--canvas", "10,10,5,5", "-o",
                                         (d / "clip.png").string()};
  const CliRun loud = run_cli(clip, d);
  ASSERT_EQ(loud.code, 0) << loud.err;
  EXPECT_NE(loud.err.find("clipped"), std::string::npos) << loud.err;
  auto quiet_clip = clip;
  quiet_clip.push_back("-q");
  const CliRun q = run_cli(quiet_clip, d);
  EXPECT_EQ(q.code, 0);
  EXPECT_EQ(q.err, "");

  // sheet: its summary and "wrote to" lines; convert: its report on stdout.
  const CliRun sheet = run_cli({"sheet", "--quiet", golden("cube.cvr"), "-o", (d / "sheets").string()}, d);
  EXPECT_EQ(sheet.code, 0) << sheet.err;
  EXPECT_EQ(sheet.err, "");
  EXPECT_TRUE(fs::exists(d / "sheets" / "cube.png"));
  const CliRun conv = run_cli({"convert", "-q", golden("turret.cvr"), (d / "t.vox").string()}, d);
  EXPECT_EQ(conv.code, 0) << conv.err;
  EXPECT_EQ(conv.out + conv.err, "");
  const CliRun gallery = run_cli({"gallery", "-q", (d / "sheets").string()}, d);
  EXPECT_EQ(gallery.code, 0);
  EXPECT_EQ(gallery.err, "");

  // Errors are not silenced.
  const CliRun missing = run_cli({"render", "-q", (d / "no_such.cvr").string(), "-o", (d / "x.png").string()}, d);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("No such file or directory"), std::string::npos) << missing.err;
  const CliRun bad = run_cli({"sheet", "-q", (d / "no_such.cvr").string(), "-o", (d / "sheets").string()}, d);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("No such file or directory"), std::string::npos) << bad.err;

  // Every subcommand takes it.
  for (const char* c : {"info", "render", "sheet", "dump", "diff", "unit", "units", "convert", "gallery"}) {
    const CliRun h = run_cli({c, "--help"}, d);
    EXPECT_NE(h.out.find("-q,--quiet"), std::string::npos) << c;
  }
}

}  // namespace
}  // namespace cvrsplat
