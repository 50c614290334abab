#include "tests/testutil.h"

#include "units/game_dir.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <sys/wait.h>

namespace fs = std::filesystem;

namespace cvrsplat::test {
namespace {
std::string existing(const char* env, const char* fallback) {
  const char* e = std::getenv(env);
  std::string p = (e && *e) ? e : fallback;
  std::error_code ec;
  return fs::is_directory(p, ec) ? p : std::string{};
}
}  // namespace

std::string smac_dir() { return existing("CVRSPLAT_SMAC", CVRSPLAT_SMAC_DIR); }
std::string refs_dir() { return existing("CVRSPLAT_REFS", CVRSPLAT_REFS_DIR); }
std::string voxels_dir() { return existing("CVRSPLAT_VOXELS", CVRSPLAT_VOXELS_DIR); }
std::string source_dir() { return CVRSPLAT_SOURCE_DIR; }
std::string binary_dir() { return CVRSPLAT_BINARY_DIR; }

std::string find_ci(const std::string& dir, const std::string& name) {
  auto game = units::GameDir::open(dir);
  return game ? game->find(name) : std::string{};
}

int sample_stride() {
  static const int stride = [] {
    const char* e = std::getenv("CVRSPLAT_TEST_SAMPLE");
    char* end = nullptr;
    const long n = e ? std::strtol(e, &end, 10) : 1;
    const int s = (e && *e && *end == 0 && n >= 2 && n <= 1000) ? int(n) : 1;
    if (s > 1) std::printf("CVRSPLAT_TEST_SAMPLE=%d: the real-data sweeps take 1 item in %d\n", s, s);
    return s;
  }();
  return stride;
}

bool in_sample(size_t index) { return index % size_t(sample_stride()) == 0; }

std::vector<std::string> sampled_cvr_files() {
  std::vector<std::string> all = smac_cvr_files(), out;
  for (size_t i = 0; i < all.size(); ++i)
    if (in_sample(i)) out.push_back(all[i]);
  return out;
}

sheet::Sheet made_sheet(const render::Scene& scene, const sheet::SheetSpec& spec, const std::string& what) {
  auto s = sheet::make_sheet(scene, spec);
  EXPECT_TRUE(s.ok()) << what << (what.empty() ? "" : ": ") << s.error().to_string();
  return s.ok() ? std::move(s).value() : sheet::Sheet{};
}

std::vector<std::string> smac_cvr_files() {
  const std::string dir = smac_dir();
  if (dir.empty()) return {};
  auto game = units::GameDir::open(dir);
  return game ? game->with_extension(".cvr") : std::vector<std::string>{};
}

CommandRun run_command(const std::string& command) {
  CommandRun r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

Bytes& Bytes::u8(uint8_t v) { b.push_back(v); return *this; }
Bytes& Bytes::u16(uint16_t v) { b.push_back(v & 0xff); b.push_back(v >> 8); return *this; }
Bytes& Bytes::i16(int16_t v) { return u16(static_cast<uint16_t>(v)); }
Bytes& Bytes::u32(uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back((v >> (8 * i)) & 0xff);
  return *this;
}
Bytes& Bytes::f32(float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  return u32(u);
}
Bytes& Bytes::str(const std::string& s) { b.insert(b.end(), s.begin(), s.end()); return *this; }
Bytes& Bytes::raw(const std::vector<uint8_t>& v) { b.insert(b.end(), v.begin(), v.end()); return *this; }
Bytes& Bytes::zeros(size_t n) { b.insert(b.end(), n, 0); return *this; }

std::vector<uint8_t> chunk(uint32_t tag, const std::vector<uint8_t>& payload) {
  Bytes out;
  out.u32(tag).u32(static_cast<uint32_t>(payload.size() + 8)).raw(payload);
  return out.b;
}

std::vector<uint8_t> cat(std::initializer_list<std::vector<uint8_t>> parts) {
  std::vector<uint8_t> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

std::vector<uint8_t> nested_containers(uint32_t tag, int levels) {
  std::vector<uint8_t> inner;
  for (int i = 0; i < levels; ++i) inner = chunk(tag, inner);
  return chunk(0x00525643, inner);  // FILE
}

Bytes vox_chunk(const char* id, const Bytes& content) {
  Bytes c;
  c.raw({uint8_t(id[0]), uint8_t(id[1]), uint8_t(id[2]), uint8_t(id[3])}).u32(uint32_t(content.size())).u32(0);
  return c.raw(content.b);
}

namespace {
void vox_str(Bytes& b, const std::string& s) { b.u32(uint32_t(s.size())).str(s); }
}  // namespace

Bytes vox_trn(int id, int child, const std::string& name, const std::string& rotation,
              const std::string& translation) {
  Bytes c;
  c.u32(uint32_t(id));
  c.u32(name.empty() ? 0 : 1);
  if (!name.empty()) { vox_str(c, "_name"); vox_str(c, name); }
  c.u32(uint32_t(child)).u32(0xffffffffu).u32(0).u32(1);  // child, reserved, layer, one frame
  c.u32(uint32_t(!rotation.empty() + !translation.empty()));
  if (!rotation.empty()) { vox_str(c, "_r"); vox_str(c, rotation); }
  if (!translation.empty()) { vox_str(c, "_t"); vox_str(c, translation); }
  return vox_chunk("nTRN", c);
}

Bytes vox_grp(int id, const std::vector<int>& children) {
  Bytes c;
  c.u32(uint32_t(id)).u32(0).u32(uint32_t(children.size()));
  for (int k : children) c.u32(uint32_t(k));
  return vox_chunk("nGRP", c);
}

Bytes vox_shp(int id, int model) {
  Bytes c;
  c.u32(uint32_t(id)).u32(0).u32(1).u32(uint32_t(model)).u32(0);
  return vox_chunk("nSHP", c);
}

Bytes vox_model(int sx, int sy, int sz, const std::vector<std::array<uint8_t, 4>>& voxels) {
  Bytes size, xyzi;
  size.u32(uint32_t(sx)).u32(uint32_t(sy)).u32(uint32_t(sz));
  xyzi.u32(uint32_t(voxels.size()));
  for (const auto& v : voxels) xyzi.raw({v[0], v[1], v[2], v[3]});
  Bytes out = vox_chunk("SIZE", size);
  return out.raw(vox_chunk("XYZI", xyzi).b);
}

std::vector<uint8_t> vox_file(const std::vector<Bytes>& chunks) {
  Bytes children;
  for (const Bytes& c : chunks) children.raw(c.b);
  Bytes file;
  file.raw({'V', 'O', 'X', ' '}).u32(200).raw({'M', 'A', 'I', 'N'}).u32(0).u32(uint32_t(children.size()));
  return file.raw(children.b).b;
}

}  // namespace cvrsplat::test
