// Decoder for .cvr bytes (docs/cvr-format.md §1–2). Every read is bounds
// checked against the enclosing chunk; counts are checked against the bytes
// that must hold them before anything is reserved, so memory stays within a
// small multiple of the input size.
#include "core/cvr_read.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <unistd.h>

#include "core/chunks.h"
#include "core/walk.h"

namespace cvrsplat::core {
namespace {

uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// §1.1: the file is one FILE chunk whose size equals the file length.
Status check_file_header(std::span<const uint8_t> head, uint64_t file_size, const std::string& label) {
  if (head.size() < kChunkHeader)
    return make_error(ErrorKind::format, label,
                      "file of " + std::to_string(file_size) + " bytes is shorter than a chunk header");
  if (le32(head.data()) != kTagFile)
    return make_error(ErrorKind::format, label, "expected the FILE tag 0x00525643 (\"CVR\\0\")");
  const uint32_t size = le32(head.data() + 4);
  if (size < kChunkHeader) return make_error(ErrorKind::format, label, "FILE", 4, "FILE size under 8");
  if (size > file_size)
    return make_error(
        ErrorKind::format, label, "FILE", 4,
        "FILE chunk claims " + std::to_string(size) + " bytes, the file has " + std::to_string(file_size));
  if (size < file_size)
    return make_error(ErrorKind::format, label, {}, size,
                      std::to_string(file_size - size) + " bytes of data past the FILE chunk");
  return Ok{};
}

struct Span {
  uint64_t begin, end;  // absolute payload range
  uint64_t size() const { return end - begin; }
};

// The decoder's steps return true on success; a failing step records its
// Error once in the Reader (fail) and returns false, so the chunk walk passes
// a bool up instead of constructing and testing a Status (a variant holding
// an Error's three strings) for every chunk. read_cvr turns the recorded
// Error into the Result.
class Reader {
 public:
  Reader(std::span<const uint8_t> b, const std::string& label) : b_(b), label_(label) {}

  // make_error with the chunk path of the scopes entered (a thin wrapper: the
  // path is the context it adds). Bad bytes unless KIND says otherwise.
  Error error(uint64_t offset, std::string message, ErrorKind kind = ErrorKind::format) const {
    std::string path;
    for (size_t i = 0; i < std::min(depth_, kMaxDepth); ++i) {
      if (!path.empty()) path += '/';
      path += tag_name(path_[i].tag);
      if (path_[i].index >= 0) {
        path += '[';
        path += std::to_string(path_[i].index);
        path += ']';
      }
    }
    return make_error(kind, label_, std::move(path), offset, std::move(message));
  }
  // Records the first failure of a decode; returns false for the step to return.
  bool fail(Error e) {
    if (!failure_) failure_ = std::move(e);
    return false;
  }
  bool fail(uint64_t offset, std::string message, ErrorKind kind = ErrorKind::format) {
    return fail(error(offset, std::move(message), kind));
  }
  Error take_failure() { return std::move(*failure_); }

  uint8_t u8(uint64_t o) const { return b_[o]; }
  // Little-endian fields, one load each on a little-endian host (GCC did
  // not merge the byte loads of the portable form).
  uint16_t u16(uint64_t o) const {
    if constexpr (std::endian::native == std::endian::little) return load<uint16_t>(o);
    return uint16_t(b_[o] | (b_[o + 1] << 8));
  }
  int16_t i16(uint64_t o) const { return int16_t(u16(o)); }
  uint32_t u32(uint64_t o) const {
    if constexpr (std::endian::native == std::endian::little) return load<uint32_t>(o);
    return uint32_t(b_[o]) | uint32_t(b_[o + 1]) << 8 | uint32_t(b_[o + 2]) << 16 |
           uint32_t(b_[o + 3]) << 24;
  }
  float f32(uint64_t o) const {
    const uint32_t u = u32(o);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  Vec3s vec3s(uint64_t o) const { return {i16(o), i16(o + 2), i16(o + 4)}; }
  // n little-endian values of T (u16, f32) from o, already bounds checked.
  template <class T>
  void copy_le(uint64_t o, T* out, size_t n) const {
    if constexpr (std::endian::native == std::endian::little) {
      if (n) std::memcpy(out, b_.data() + o, n * sizeof(T));
    } else {
      for (size_t i = 0; i < n; ++i) {
        if constexpr (sizeof(T) == 2) out[i] = T(u16(o + 2 * i));
        else out[i] = f32(o + 4 * i);
      }
    }
  }
  // The bytes of a string chunk; assigned straight into the Model's string
  // (a temporary std::string and its move cost a second copy).
  std::string_view text(Span s) const {
    return std::string_view(reinterpret_cast<const char*>(b_.data() + s.begin), s.size());
  }
  uint64_t file_size() const { return b_.size(); }
  const uint8_t* data() const { return b_.data(); }
  std::span<const uint8_t> header_bytes() const { return b_.first(std::min<size_t>(b_.size(), 8)); }
  const std::string& label() const { return label_; }

  // Scoped chunk-path element for error messages: the tag (named only when
  // an error is built), so entering a chunk costs two stores; the decoder
  // only descends into known containers, so the depth is small and bounded.
  struct Scope {
    Reader& r;
    Scope(Reader& reader, uint32_t tag, int64_t index = -1) : r(reader) {
      if (r.depth_ < kMaxDepth) r.path_[r.depth_] = {tag, index};
      ++r.depth_;
    }
    ~Scope() { --r.depth_; }
  };

  // Walks the children of [parent.begin, parent.end): calls fn(tag, header
  // offset, payload span) for each, which returns false on failure; §1.1
  // rules on sizes.
  template <class Fn>
  bool children(Span parent, Fn&& fn) {
    uint64_t p = parent.begin;
    while (p < parent.end) {
      if (parent.end - p < kChunkHeader) [[unlikely]]
        return fail(p, "truncated chunk header: " + std::to_string(parent.end - p) +
                           " bytes left in the parent, a header needs 8");
      const uint32_t tag = u32(p), size = u32(p + 4);
      if (size < kChunkHeader) [[unlikely]]
        return fail(p + 4, "chunk size " + std::to_string(size) + " is under 8");
      if (size > parent.end - p) [[unlikely]]
        return fail(p + 4, "chunk " + std::string(tag_name(tag)) + " of " + std::to_string(size) +
                               " bytes runs past its parent (" + std::to_string(parent.end - p) +
                               " bytes left)");
      if (!fn(tag, p, Span{p + kChunkHeader, p + size})) return false;
      p += size;
    }
    return true;
  }

  bool need(Span s, uint64_t bytes, const char* what) {
    if (s.size() >= bytes) [[likely]]
      return true;
    return fail(s.begin, std::string(what) + " payload is " + std::to_string(s.size()) +
                             " bytes, expected at least " + std::to_string(bytes));
  }

 private:
  struct PathPart {  // no initialisers: only the first depth_ are read
    uint32_t tag;
    int64_t index;  // OBJECT_CONTAINER[index]; -1 for none
  };
  static constexpr size_t kMaxDepth = 8;
  template <class T>
  T load(uint64_t o) const {
    T v;
    std::memcpy(&v, b_.data() + o, sizeof v);
    return v;
  }

  std::span<const uint8_t> b_;
  const std::string& label_;
  PathPart path_[kMaxDepth];
  size_t depth_ = 0;
  std::optional<Error> failure_;
};

class ModelDecoder {
 public:
  // `source`, when given, holds the bytes of `b`: the tables then view them.
  ModelDecoder(std::span<const uint8_t> b, const std::string& label, Model& out, const SharedBytes* source)
      : r_(b, label), m_(out), source_(source) {}

  Status run() {
    CVRSPLAT_RETURN_IF_ERROR(check_file_header(r_.header_bytes(), r_.file_size(), r_.label()));
    const uint32_t size = r_.u32(4);
    m_.has_palette = false;  // until PALETTE_DATA is read
    Reader::Scope scope(r_, kTagFile);
    if (!r_.children(Span{kChunkHeader, size},
                     [&](uint32_t tag, uint64_t at, Span s) { return file_child(tag, at, s); }))
      return r_.take_failure();
    return Ok{};  // without PALETTE_DATA the tables stay all zero
  }

 private:
  bool file_child(uint32_t tag, uint64_t at, Span s) {
    Reader::Scope scope(r_, tag);
    switch (tag) {
      case kTagVersion:
        if (!r_.need(s, 4, "VERSION")) return false;
        m_.version = r_.f32(s.begin);
        return true;
      case kTagDbName: m_.db_name = r_.text(s); return true;
      case kTagPaletteContainer:
        return r_.children(s, [&](uint32_t t, uint64_t a, Span c) { return palette_child(t, a, c); });
      case kTagSceneContainer:
        return r_.children(s, [&](uint32_t t, uint64_t a, Span c) { return scene_child(t, a, c); });
      default: return unknown(tag, at, s);
    }
  }

  bool unknown(uint32_t tag, uint64_t at, Span s) {
    // §1.1: the engine skips unknown tags; we list them for `info`.
    m_.unknown_chunks.push_back(UnknownChunk{tag, uint32_t(s.end - at), at});
    return true;
  }

  bool palette_child(uint32_t tag, uint64_t at, Span s) {
    Reader::Scope scope(r_, tag);
    switch (tag) {
      case kTagPaletteName: m_.palette_name = r_.text(s); return true;
      case kTagPaletteData: {
        // §1.1: u8 first; u8 last; u8 rgb[256][3]; u8 shade[24][256] at +0x302.
        if (!r_.need(s, kPaletteDataSize, "PALETTE_DATA")) return false;
        m_.first_index = r_.u8(s.begin);
        m_.last_index = r_.u8(s.begin + 1);
        tables(s.begin);
        m_.has_palette = true;
        return true;
      }
      case kTagMaterial: {
        // §1.1: 4-byte prefix (u16 count, u16 unknown) + u16[24][256].
        if (!r_.need(s, kMaterialSize, "MATERIAL")) return false;
        Material& mat = m_.material.emplace();
        mat.count = r_.u16(s.begin);
        mat.unknown = r_.u16(s.begin + 2);
        r_.copy_le(s.begin + 4, mat.table.data(), mat.table.size());
        return true;
      }
      default: return unknown(tag, at, s);
    }
  }

  bool scene_child(uint32_t tag, uint64_t at, Span s) {
    if (tag == kTagObjectContainer) {
      Reader::Scope scope(r_, tag, int64_t(m_.objects.size()));
      Object& obj = m_.objects.emplace_back();
      return r_.children(s, [&](uint32_t t, uint64_t a, Span c) { return object_child(obj, t, a, c); });
    }
    Reader::Scope scope(r_, tag);
    switch (tag) {
      case kTagSceneName: m_.scene_name = r_.text(s); return true;
      case kTagObjectCounter:
        if (!r_.need(s, 4, "OBJECT_COUNTER")) return false;
        m_.declared_objects = r_.u32(s.begin);
        // Each object needs at least an 8-byte container header, so a count the
        // file cannot hold is not trusted for the reservation.
        if (m_.objects.empty() && uint64_t(m_.declared_objects) * kChunkHeader <= r_.file_size())
          m_.objects.reserve(m_.declared_objects);
        return true;
      case kTagFrameCounter:
        if (!r_.need(s, 4, "FRAME_COUNTER")) return false;
        m_.frames = r_.u32(s.begin);
        have_frames_ = true;
        return true;
      default: return unknown(tag, at, s);
    }
  }

  bool object_child(Object& obj, uint32_t tag, uint64_t at, Span s) {
    Reader::Scope scope(r_, tag);
    switch (tag) {
      case kTagObjectName: obj.name = r_.text(s); return true;
      case kTagGeometryContainer:
        return r_.children(s, [&](uint32_t t, uint64_t a, Span c) {
          Reader::Scope inner(r_, t);
          if (t == kTagVoxelObject) return voxel_object(obj, c);
          if (t == kTagAllocHint) return true;  // §1.1: an allocation hint, ignored
          return unknown(t, a, c);
        });
      case kTagAnimationContainer:
        obj.has_animation = true;
        return r_.children(s, [&](uint32_t t, uint64_t a, Span c) {
          return animation_child(obj.anim, t, a, c);
        });
      default: return unknown(tag, at, s);
    }
  }

  // §1.1: exactly frames, frames·12 and frames·36 bytes (the engine reads that many).
  bool animation_child(Animation& anim, uint32_t tag, uint64_t at, Span s) {
    Reader::Scope scope(r_, tag);
    uint64_t stride = 0;
    if (tag == kTagObjectFlag) stride = 1;
    else if (tag == kTagObjectLocation) stride = 12;
    else if (tag == kTagObjectMatrix) stride = 36;
    else return unknown(tag, at, s);
    if (!have_frames_)
      return r_.fail(at, "animation chunk before FRAME_COUNTER: its size depends on the frame count");
    const uint64_t need = stride * uint64_t(m_.frames);
    if (s.size() < need)
      return r_.fail(s.begin, "payload is " + std::to_string(s.size()) + " bytes, " +
                                  std::to_string(m_.frames) + " frames need " + std::to_string(need));
    const uint32_t f = m_.frames;
    if (tag == kTagObjectFlag) {
      anim.flags = array<uint8_t>(f, at);
      anim.flags.resize(f);
      if (f) std::memcpy(anim.flags.data(), r_.data() + s.begin, f);  // empty: no data()
    } else if (tag == kTagObjectLocation) {
      anim.location = array<Vec3f>(f, at);
      anim.location.resize(f);
      if (f) r_.copy_le(s.begin, anim.location.data()->data(), 3 * size_t(f));
    } else {
      anim.matrix = array<Mat3f>(f, at);
      anim.matrix.resize(f);
      if (f) r_.copy_le(s.begin, anim.matrix.data()->data(), 9 * size_t(f));
    }
    return true;
  }

  // The palette and shade tables of the PALETTE_DATA payload at `at`: views
  // of the shared input bytes, or of one shared copy of both when the input
  // is a span this decode does not own (core/model.h, Storage). Both tables
  // are arrays of bytes, so any offset is aligned for them.
  void tables(uint64_t at) {
    using Palette = Model::PaletteTable;
    using Shade = Model::ShadeTable;
    static_assert(alignof(Palette) == 1 && alignof(Shade) == 1 && sizeof(Palette) == 768 &&
                  sizeof(Shade) == kPaletteDataSize - kShadeOffset);
    if (source_) {
      const uint8_t* base = (*source_)->data() + at;
      m_.palette = SharedTable<Palette>::view(*source_, reinterpret_cast<const Palette*>(base + 2));
      m_.shade = SharedTable<Shade>::view(*source_, reinterpret_cast<const Shade*>(base + kShadeOffset));
      return;
    }
    struct Both {
      Palette palette;
      Shade shade;
    };
    auto copy = std::make_shared<Both>();
    std::memcpy(copy->palette.data(), r_.data() + at + 2, sizeof copy->palette);
    std::memcpy(copy->shade.data(), r_.data() + at + kShadeOffset, sizeof copy->shade);
    m_.palette = SharedTable<Palette>::view(copy, &copy->palette);
    m_.shade = SharedTable<Shade>::view(copy, &copy->shade);
  }

  // How many LOD headers the chain of next offsets from the first header
  // reaches inside the payload (the list is reserved once). Only a bound for
  // the reservation: the loop of voxel_object checks each header itself.
  size_t count_lods(Span s) const {
    size_t n = 1;
    for (uint64_t o = 0; s.size() - o >= kVoxelHeaderSize && (r_.u32(s.begin + o) & kFlagNextLod); ++n) {
      const uint32_t next = r_.u32(s.begin + o + 0x0C);
      if (next == 0 || next > s.size() - o) break;
      o += next;
    }
    return n;
  }

  // §1.3 and §2: LOD blocks, jump groups, the move-then-plot walk.
  bool voxel_object(Object& obj, Span s) {
    obj.lods.reserve(obj.lods.size() + count_lods(s));
    uint64_t o = 0;  // header offset relative to the payload
    for (int level = 0;; ++level) {
      const uint64_t h = s.begin + o;
      if (s.size() - o < kVoxelHeaderSize)
        return r_.fail(h, "truncated VOXEL_HEADER of LOD " + std::to_string(level) + ": " +
                              std::to_string(s.size() - o) + " bytes left, 42 needed");
      // Built in place in the list (reserved above): no block on the stack to move.
      LodBlock& blk = obj.lods.emplace_back();
      blk.file_offset = h;
      blk.flags = r_.u32(h);
      blk.size = r_.u32(h + 0x04);
      blk.units_per_voxel = r_.f32(h + 0x08);
      blk.next_offset = r_.u32(h + 0x0C);
      blk.last_byte = r_.u32(h + 0x10);
      blk.bbox_extent = r_.vec3s(h + 0x14);
      blk.bbox_min = r_.vec3s(h + 0x1A);
      blk.start = r_.vec3s(h + 0x20);
      blk.declared_count = r_.u32(h + 0x26);
      if (blk.flags & kFlagSubBlocks)
        return r_.fail(h, "VOXEL_HEADER flag 4 (sub-block format) is unsupported: it never occurs "
                          "in real files and its meaning is disputed (cvr-format §1.3, engine-render §3)");
      const uint64_t block_end = o + uint64_t(blk.last_byte) + 1;  // relative
      if (block_end > s.size() || block_end < o + kVoxelHeaderSize + kBlockPadding)
        return r_.fail(h + 0x10, "LOD block end +0x10 = " + std::to_string(blk.last_byte) +
                                     " must leave room for the header and 5 padding bytes within "
                                     "the " + std::to_string(s.size() - o) + " bytes left");
      const uint64_t data_end = s.begin + block_end - kBlockPadding;  // absolute
      if (!(blk.jump_groups() ? jump_groups(blk, h, data_end) : plain_chain(blk, h, data_end))) return false;
      blk.voxels.resize(used_);
      if (!(blk.flags & kFlagNextLod)) return true;
      const uint32_t next = blk.next_offset;
      if (next == 0 || next > s.size() - o)
        return r_.fail(h + 0x0C, "next LOD offset " + std::to_string(next) +
                                     " does not point forward inside VOXEL_OBJECT");
      // §1.3: a block's last byte is the next header's offset − 1 in every real
      // file. Blocks that overlap would each walk the shared bytes again, and
      // each reserve for them: n aliased blocks cost n times the input.
      if (next <= blk.last_byte)
        return r_.fail(h + 0x0C, "next LOD header at +" + std::to_string(next) +
                                     " lies inside this LOD block (its last byte is +" +
                                     std::to_string(blk.last_byte) + "): LOD blocks must not overlap");
      o += next;
    }
  }

  // The jump groups of the block whose header is at h, up to data_end.
  bool jump_groups(LodBlock& blk, uint64_t h, uint64_t data_end) {
    uint64_t p = h + kVoxelHeaderSize;
    // The arrays are carved from the arena at their final size, counted by
    // hopping the group headers first (one read per group).
    uint64_t entries = 0, groups = 0;
    for (uint64_t g = p; g + kJumpHeaderSize <= data_end; ++groups) {
      const uint64_t n = r_.u32(g + 0x18), q = g + kJumpHeaderSize;
      if (n * 3 > data_end - q) break;  // the walk below reports it
      entries += n;
      g = q + 3 * n;
    }
    carve(blk, entries, groups, h);
    while (p + kJumpHeaderSize <= data_end) {
      Chain c;
      c.header_offset = uint32_t(p);
      c.origin = r_.vec3s(p);
      c.bbox_min = r_.vec3s(p + 0x06);
      c.bbox_extent = r_.vec3s(p + 0x0C);
      const Vec3s off = r_.vec3s(p + 0x12);
      c.entries = r_.u32(p + 0x18);
      const uint32_t jflags = r_.u32(p + 0x1C);
      if (jflags & 1)
        return r_.fail(p + 0x1C, "JumpFlags bit 1 (extended jump header) is unsupported: it "
                                 "never occurs in real files and its meaning is disputed");
      for (int a = 0; a < 3; ++a) {
        const int v = int(c.origin[a]) + int(off[a]);
        if (v < INT16_MIN || v > INT16_MAX) return r_.fail(p + 0x12, "jump group start overflows int16");
        c.start[a] = int16_t(v);
      }
      const uint64_t q = p + kJumpHeaderSize;
      if (uint64_t(c.entries) * 3 > data_end - q)
        return r_.fail(p + 0x18, "jump group claims " + std::to_string(c.entries) + " entries (" +
                                     std::to_string(uint64_t(c.entries) * 3) + " bytes), only " +
                                     std::to_string(data_end - q) + " bytes are left before the padding");
      if (!walk(blk, c, q)) return false;
      blk.chains.push_back(c);
      p = q + 3 * uint64_t(c.entries);
    }
    return true;
  }

  // The single chain of a block without jump groups.
  bool plain_chain(LodBlock& blk, uint64_t h, uint64_t data_end) {
    const uint64_t p = h + kVoxelHeaderSize;
    Chain c;
    c.bbox_min = blk.bbox_min;
    c.bbox_extent = blk.bbox_extent;
    c.start = blk.start;
    c.entries = blk.declared_count;
    if (uint64_t(c.entries) * 3 > data_end - p)
      return r_.fail(h + 0x26, "VOXEL_HEADER claims " + std::to_string(c.entries) + " entries, only " +
                                   std::to_string((data_end - p) / 3) + " fit before the padding");
    carve(blk, c.entries, 1, h);
    if (!walk(blk, c, p)) return false;
    blk.chains.push_back(c);
    return true;
  }

  // §2: move first, then plot; direction 26 = STOP draws nothing. Writes into
  // the block's pre-sized arrays at index `used_` (no per-voxel allocation).
  // The kernels of core/walk.h walk up to each entry of code ≥ 26 (a STOP is
  // skipped here, any other such code is the error) and only as far as no
  // coordinate can leave int16: a step moves each axis by at most 1, so from
  // a position p that holds for 32767 − max|p| steps. At the edge itself one
  // entry at a time is walked, after checking where its step leads.
  bool walk(LodBlock& blk, Chain& c, uint64_t q) {
    Voxels& v = blk.voxels;
    if (c.entries > v.x.capacity() - used_) {  // more than counted: never with carve's count
      v.resize(used_);
      v.reserve(used_ + c.entries);
    }
    c.first = uint32_t(used_);
    WalkPos pos{c.start[0], c.start[1], c.start[2]};
    uint64_t i = 0;
    while (i < c.entries) {
      const uint64_t at = q + 3 * i;
      const int64_t reach = std::max({std::abs(pos[0]), std::abs(pos[1]), std::abs(pos[2])});
      uint64_t run = std::min<uint64_t>(c.entries - i, uint64_t(std::max<int64_t>(0, INT16_MAX - reach)));
      if (run == 0) {  // at the int16 edge: one entry, once its step is known to stay inside
        const uint32_t d = r_.u8(at) >> 3;
        if (d < uint32_t(kDirStop)) {
          const Step st = direction_steps()[d];
          const int32_t x = pos[0] + st.dx, y = pos[1] + st.dy, z = pos[2] + st.dz;
          if (std::min({x, y, z}) < INT16_MIN || std::max({x, y, z}) > INT16_MAX)
            return r_.fail(at, "voxel coordinate overflows int16");
        }
        run = 1;
      }
      const WalkOut out{v.x.data() + used_, v.y.data() + used_, v.z.data() + used_,
                        v.normal.data() + used_, v.colour.data() + used_, v.dir.data() + used_};
      const size_t k = walk_run(r_.data() + at, run, r_.file_size() - at, pos, out);
      used_ += k;
      i += k;
      if (k == run) continue;
      const uint32_t d = r_.u8(q + 3 * i) >> 3;  // the kernel stopped before a code >= 26
      if (d != uint32_t(kDirStop))
        return r_.fail(q + 3 * i, "direction code " + std::to_string(d) + " (expected 0..26)");
      ++i;
    }
    c.count = uint32_t(used_) - c.first;
    return true;
  }

  // Arrays of a LOD block, all in one piece of the arena: `voxels` voxels
  // (STOPs included, so an upper bound) and `chains` chains.
  void carve(LodBlock& blk, uint64_t voxels, uint64_t chains, uint64_t at) {
    static_assert(alignof(Chain) >= alignof(int16_t) && sizeof(Chain) % alignof(int16_t) == 0);
    used_ = 0;
    const size_t n = size_t(voxels);
    const size_t total = size_t(chains) * sizeof(Chain) + n * kVoxelArrayBytes;
    std::byte* p = total ? bytes(total, alignof(Chain), at) : nullptr;
    const auto take = [&]<class T>(PodArray<T>& a, size_t count) {
      if (count == 0) return;  // stays empty, as Arena::array gives it
      a = PodArray<T>::borrowed(reinterpret_cast<T*>(p), count);
      p += count * sizeof(T);
    };
    take(blk.chains, size_t(chains));
    Voxels& v = blk.voxels;
    take(v.x, n), take(v.y, n), take(v.z, n), take(v.normal, n), take(v.colour, n), take(v.dir, n);
  }
  static constexpr size_t kVoxelArrayBytes = 3 * sizeof(int16_t) + sizeof(uint16_t) + 2 * sizeof(uint8_t);

  // n elements (or raw bytes) from the Model's arena for data read at or
  // after `at`. The first request sizes the arena's block for the rest of
  // the file: the arrays carved from its bytes are at most 10/3 of them (10
  // bytes per 3-byte entry; chains, tracks and alignment take less per byte
  // of the headers and tracks they come from), so one block holds the whole
  // model and the memory bound of cvr_read.h holds.
  std::byte* bytes(size_t n, size_t align, uint64_t at) {
    size_arena(at);
    return m_.arena.bytes(n, align);
  }
  template <class T>
  PodArray<T> array(uint64_t n, uint64_t at) {
    size_arena(at);
    return m_.arena.array<T>(size_t(n));
  }
  void size_arena(uint64_t at) {
    if (arena_sized_) return;
    m_.arena.set_next_block(size_t((r_.file_size() - at) * 10 / 3 + 64));
    arena_sized_ = true;
  }

  Reader r_;
  Model& m_;
  const SharedBytes* source_;
  bool have_frames_ = false;
  bool arena_sized_ = false;
  size_t used_ = 0;  // voxels written into the current block
};

class TreeLister {
 public:
  TreeLister(std::span<const uint8_t> b, const std::string& label) : r_(b, label) {}

  Result<std::vector<ChunkNode>> run() {
    if (r_.file_size() < kChunkHeader) return r_.error(0, "file is shorter than a chunk header");
    if (!list(Span{0, r_.file_size()}, 0)) return r_.take_failure();
    return std::move(out_);
  }

 private:
  bool list(Span parent, int depth) {
    return r_.children(parent, [&](uint32_t tag, uint64_t at, Span s) {
      ChunkNode n{tag, at, uint32_t(s.end - at), depth, {}};
      if (is_string_chunk(tag)) n.text = std::string(r_.text(s));
      if ((tag == kTagObjectCounter || tag == kTagFrameCounter) && s.size() >= 4)
        n.text = std::to_string(r_.u32(s.begin));
      out_.push_back(std::move(n));
      if (!is_container(tag)) return true;
      if (depth + 1 >= kMaxChunkDepth && s.size() > 0)
        return r_.fail(at,
                       "containers nest deeper than " + std::to_string(kMaxChunkDepth) +
                           " levels (the limit; the game's files nest 5 deep)",
                       ErrorKind::limit);
      Reader::Scope scope(r_, tag);
      return list(s, depth + 1);
    });
  }

  Reader r_;
  std::vector<ChunkNode> out_;
};
}  // namespace

namespace {

Result<Model> decode(std::span<const uint8_t> bytes, const std::string& label, const SharedBytes* source) {
  // Decoded in place and returned by NRVO: a Model holds ~13 KiB (MATERIAL),
  // and moving it twice cost more than decoding a small file's voxels.
  Result<Model> out{std::in_place};
  if (Status s = ModelDecoder(bytes, label, *out, source).run(); !s) out = Result<Model>(std::move(s.error()));
  return out;
}

}  // namespace

Result<Model> read_cvr(std::span<const uint8_t> bytes, const std::string& label) {
  return decode(bytes, label, nullptr);
}

Result<Model> read_cvr(const SharedBytes& bytes, const std::string& label) {
  if (!bytes) return decode({}, label, nullptr);
  return decode(*bytes, label, &bytes);
}

Result<Model> read_cvr(std::vector<uint8_t>&& bytes, const std::string& label) {
  return read_cvr(std::make_shared<const std::vector<uint8_t>>(std::move(bytes)), label);
}

Result<std::vector<ChunkNode>> chunk_tree(std::span<const uint8_t> bytes, const std::string& label) {
  return TreeLister(bytes, label).run();
}

namespace {

// Standard input ("-", core/file_read.h): the FILE header is read first and
// the rest only up to the size it declares (+1 to tell a longer stream), so
// a stream that is not a .cvr, or runs on past its FILE chunk, is refused
// without being read to its end.
Result<Model> load_cvr_stdin(ReadStats* stats) {
  CVRSPLAT_RETURN_IF_ERROR(claim_stdin());
  std::vector<uint8_t> bytes;
  CVRSPLAT_RETURN_IF_ERROR(read_stream_until(STDIN_FILENO, kStdinLabel, bytes, kChunkHeader));
  if (stats) stats->bytes_read = bytes.size();
  // A header that does not fit what it claims is refused by check_file_header
  // below, as for a file of that size.
  const bool header = bytes.size() == kChunkHeader && le32(bytes.data()) == kTagFile;
  const uint32_t declared = header ? le32(bytes.data() + 4) : 0;
  if (header && declared >= kChunkHeader) {
    CVRSPLAT_RETURN_IF_ERROR(read_stream_until(STDIN_FILENO, kStdinLabel, bytes, uint64_t(declared) + 1));
    if (stats) stats->bytes_read = bytes.size();
    if (bytes.size() > declared)
      return make_error(ErrorKind::format, kStdinLabel, {}, declared,
                        "more data than the " + std::to_string(declared) + " bytes the FILE chunk declares");
  }
  CVRSPLAT_RETURN_IF_ERROR(check_file_header(bytes, bytes.size(), kStdinLabel));
  return read_cvr(std::move(bytes), kStdinLabel);
}

}  // namespace

Result<Model> load_cvr(const std::string& path, ReadStats* stats) {
  if (is_stdin_path(path)) return load_cvr_stdin(stats);
  // Check the FILE header before reading the rest, so a large file that is
  // not a .cvr costs 8 bytes of reading, not its whole size.
  CVRSPLAT_TRY(file, open_input(path));
  uint8_t head[8] = {};
  const size_t got = file.size() >= 8 && file.read_at(0, head) ? 8 : 0;
  if (stats) stats->bytes_read = got;
  CVRSPLAT_RETURN_IF_ERROR(check_file_header(std::span<const uint8_t>(head, got), file.size(), path));
  CVRSPLAT_TRY(bytes, file.read_all());
  if (stats) stats->bytes_read = bytes.size();
  return read_cvr(std::move(bytes), path);
}

}  // namespace cvrsplat::core
