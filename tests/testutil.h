// Shared test helpers: where the real data lives, and a small chunk builder
// for byte-array fixtures.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "sheet/sheet.h"

namespace cvrsplat::test {

// Real-data folders: env CVRSPLAT_SMAC / CVRSPLAT_REFS / CVRSPLAT_VOXELS, else
// the ../shared/testdata default. Empty when the folder does not exist, so a
// test can GTEST_SKIP() with a message.
std::string smac_dir();
std::string refs_dir();
std::string voxels_dir();
std::string source_dir();
std::string binary_dir();

// Finds NAME in DIR ignoring case (units::GameDir::find); empty if absent.
std::string find_ci(const std::string& dir, const std::string& name);

// The .cvr files of smac_dir() (any case of the extension), sorted; empty without it.
std::vector<std::string> smac_cvr_files();

// Sampling of the exhaustive real-data sweeps. The sanitizer stage of .ci/test sets
// CVRSPLAT_TEST_SAMPLE=N, and a sweep then takes items 0, N, 2N, ... (in_sample); the
// release stage leaves it unset and every item is checked. sample_stride() is 1 unless the
// variable holds an integer in [2, 1000]; the first call prints the stride when it is not 1.
int sample_stride();
bool in_sample(size_t index);
// smac_cvr_files() thinned by in_sample.
std::vector<std::string> sampled_cvr_files();

// Runs a shell command (stderr folded into stdout) and returns its exit code
// (-1 if it did not exit normally) and output.
struct CommandRun {
  int code = -1;
  std::string out;
};
CommandRun run_command(const std::string& command);

// sheet::make_sheet of a spec within every limit: a test failure naming WHAT
// (and an empty Sheet) otherwise.
sheet::Sheet made_sheet(const render::Scene& scene, const sheet::SheetSpec& spec, const std::string& what = {});

// Little-endian byte builder for hand-made fixtures.
struct Bytes {
  std::vector<uint8_t> b;
  Bytes& u8(uint8_t v);
  Bytes& u16(uint16_t v);
  Bytes& i16(int16_t v);
  Bytes& u32(uint32_t v);
  Bytes& f32(float v);
  Bytes& str(const std::string& s);
  Bytes& raw(const std::vector<uint8_t>& v);
  Bytes& zeros(size_t n);
  size_t size() const { return b.size(); }
};

// A chunk: tag, size = 8 + payload, payload.
std::vector<uint8_t> chunk(uint32_t tag, const std::vector<uint8_t>& payload);
std::vector<uint8_t> cat(std::initializer_list<std::vector<uint8_t>> parts);
// A FILE chunk holding LEVELS chunks of TAG, each inside the one before.
std::vector<uint8_t> nested_containers(uint32_t tag, int levels);

// MagicaVoxel .vox fixtures (ephtracy's spec): a chunk "ID" with its content
// and no children; scene-graph nodes; a whole file (VOX 200, MAIN holding CHUNKS).
Bytes vox_chunk(const char* id, const Bytes& content);
Bytes vox_trn(int id, int child, const std::string& name = {}, const std::string& rotation = {},
              const std::string& translation = {});
Bytes vox_grp(int id, const std::vector<int>& children);
Bytes vox_shp(int id, int model);
Bytes vox_model(int sx, int sy, int sz, const std::vector<std::array<uint8_t, 4>>& voxels);  // SIZE + XYZI
std::vector<uint8_t> vox_file(const std::vector<Bytes>& chunks);

}  // namespace cvrsplat::test
