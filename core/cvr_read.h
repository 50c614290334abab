// cvrsplat::core — decoding .cvr bytes.
//
// read_cvr parses the whole chunk tree with a bounds check on every read and
// returns the Model or an Error (file label, chunk path, absolute offset,
// what was expected). It never throws, never asserts on input, and allocates
// at most a small multiple of the input size: every count is checked against
// the bytes that must hold it before anything is reserved. Cost: one pass
// over the bytes; the arrays are carved from one arena block per Model
// (core/model.h, Storage) sized from the input; what is still allocated per
// object is its LOD list (and a name over 15 characters).
// The palette and shade tables view the input when the Model may keep it
// (the SharedBytes and moved-vector overloads; see read_cvr below).
//
// chunk_tree lists every chunk (including unknown ones) for `cvrsplat info`,
// down to kMaxChunkDepth levels of containers; a deeper file is an Error that
// names the limit (the listing recurses once per level, and its text grows
// with the depth, so both stay bounded).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/file_read.h"  // read_file_bytes, for the callers that decode bytes
#include "core/model.h"
#include "core/result.h"

namespace cvrsplat::core {

struct ChunkNode {
  uint32_t tag = 0;
  uint64_t offset = 0;  // absolute offset of the chunk header
  uint32_t size = 0;    // including the 8-byte header
  int depth = 0;
  std::string text;     // the string of name chunks; the decimal value of counters
};

// The game's files nest 5 deep (FILE/SCENE/OBJECT/GEOMETRY/VOXEL_OBJECT); the
// decoder itself only descends into known containers, so it never nests deeper.
inline constexpr int kMaxChunkDepth = 64;

// The input of a decode that the Model may keep (core/model.h, Storage).
using SharedBytes = std::shared_ptr<const std::vector<uint8_t>>;

// Three ways to hand over the bytes, one decoder: from a span the caller
// keeps, the palette and shade tables are copied (6.9 KB, once per Model);
// from bytes given up (moved in) or shared, they are views into those bytes,
// which the Model then keeps alive (load_cvr reads a file that way). A null
// SharedBytes decodes as empty input.
Result<Model> read_cvr(std::span<const uint8_t> bytes, const std::string& label = {});
Result<Model> read_cvr(const SharedBytes& bytes, const std::string& label = {});
Result<Model> read_cvr(std::vector<uint8_t>&& bytes, const std::string& label = {});
Result<std::vector<ChunkNode>> chunk_tree(std::span<const uint8_t> bytes,
                                          const std::string& label = {});

// Decodes a file. Its 8-byte FILE header is checked against the file size
// before the rest is read, so a file that is not a .cvr (or claims another
// size) costs 8 bytes of reading whatever its length.
struct ReadStats {
  uint64_t bytes_read = 0;
};
Result<Model> load_cvr(const std::string& path, ReadStats* stats = nullptr);

// Memory bound of read_cvr, tested: the decoder allocates at most
// kDecodeMemoryFactor × input bytes + kDecodeMemorySlack in all.
inline constexpr uint64_t kDecodeMemoryFactor = 32;
inline constexpr uint64_t kDecodeMemorySlack = 64 * 1024;

}  // namespace cvrsplat::core
