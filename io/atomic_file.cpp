#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <utility>

#include "render/stage_stats.h"

namespace cvrsplat::io {
namespace fs = std::filesystem;
using render::Stage;
using render::StageTimer;

namespace {

core::Error fail(const std::string& path, std::string what) { return {path, {}, 0, std::move(what)}; }

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

// Creates a fresh, empty file next to PATH and returns its name. O_EXCL makes
// the name ours even with other writers in the folder; the counter keeps
// names distinct between threads of this process.
core::Result<std::string> create_temp(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..")
    return fail(path, "output path does not name a file");
  const fs::path dir = target.parent_path();
  for (int attempt = 0; attempt < 16; ++attempt) {
    const std::string temp_name = "." + name + ".tmp-" + std::to_string(::getpid()) + "-" +
                                  std::to_string(counter.fetch_add(1));
    const std::string temp = (dir / temp_name).string();
    // 0666 and the umask, as for any file the user creates (mkstemp would force 0600).
    int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return temp;
    }
    if (errno != EEXIST) return fail(path, errno_text("cannot create a temporary file in its folder"));
  }
  return fail(path, "cannot find a free temporary file name in its folder");
}

core::Status write_all(const std::string& temp, std::span<const uint8_t> bytes) {
  int fd = ::open(temp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) return fail(temp, errno_text("open"));
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      core::Error e = fail(temp, errno_text("write"));
      ::close(fd);
      return e;
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) return fail(temp, errno_text("close"));
  return core::Ok{};
}

}  // namespace

core::Status write_atomic(const std::string& path, const TempWriter& writer) {
  std::optional<StageTimer> io(std::in_place, Stage::io);
  auto temp = create_temp(path);
  io.reset();
  if (!temp) return temp.error();
  core::Status written = core::Ok{};
  try {
    written = writer(*temp);
  } catch (const std::exception& ex) {
    written = fail(path, std::string("writer threw: ") + ex.what());
  } catch (...) {
    written = fail(path, "writer threw");
  }
  if (!written) {
    ::unlink(temp->c_str());
    core::Error e = written.error();
    // Name the target, not the temporary file the writer saw.
    if (!e.file.empty() && e.file != *temp && e.file != path) e.message = e.file + ": " + e.message;
    e.file = path;
    return e;
  }
  const StageTimer rename_io(Stage::io);
  if (::rename(temp->c_str(), path.c_str()) != 0) {
    core::Error e = fail(path, errno_text("cannot rename the temporary file into place"));
    ::unlink(temp->c_str());
    return e;
  }
  return core::Ok{};
}

core::Status write_file_atomic(const std::string& path, std::span<const uint8_t> bytes) {
  return write_atomic(path, [bytes](const std::string& temp) {
    const StageTimer io(Stage::io);
    return write_all(temp, bytes);
  });
}

core::Status check_not_input(const std::string& output, const std::string& input) {
  std::error_code ec1, ec2;
  const fs::path out = fs::weakly_canonical(fs::absolute(output, ec1), ec1);
  const fs::path in = fs::weakly_canonical(fs::absolute(input, ec2), ec2);
  bool same = !ec1 && !ec2 && out == in;
  if (!same) {
    std::error_code ec;
    same = fs::equivalent(output, input, ec) && !ec;  // hard links, bind mounts
  }
  if (same) return fail(output, "refusing to overwrite the input file " + input);
  return core::Ok{};
}

}  // namespace cvrsplat::io
