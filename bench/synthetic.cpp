#include "bench/synthetic.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/chunks.h"
#include "core/model.h"

namespace cvrsplat::bench {
namespace {

struct Out {
  std::vector<uint8_t> b;
  void u8(uint8_t v) { b.push_back(v); }
  void u16(uint16_t v) { u8(v & 0xff); u8(v >> 8); }
  void u32(uint32_t v) { for (int i = 0; i < 4; ++i) u8(uint8_t(v >> (8 * i))); }
  void f32(float f) { uint32_t u; std::memcpy(&u, &f, 4); u32(u); }
  size_t open(uint32_t tag) { u32(tag); u32(0); return b.size() - 8; }
  void close(size_t at) {
    const uint32_t size = uint32_t(b.size() - at);
    std::memcpy(b.data() + at + 4, &size, 4);  // little-endian host (x86-64)
  }
};

// Direction code of a unit step (§2): dd = 9(dx+1) + 3(dy+1) + (dz+1), d = dd − (dd > 13).
uint8_t dir_code(int dx, int dy, int dz) {
  const int dd = 9 * (dx + 1) + 3 * (dy + 1) + (dz + 1);
  return uint8_t(dd > 13 ? dd - 1 : dd);
}

}  // namespace

std::vector<uint8_t> serpentine_cvr(uint32_t voxels, float upp) {
  // A cube-ish box holding the voxels, walked row by row, layer by layer.
  const int side = std::max(1, int(std::ceil(std::cbrt(double(voxels)))));
  std::vector<uint8_t> entries;
  entries.reserve(size_t(voxels) * 3 + 3);
  int x = -1, y = 0, z = 0, sx = 1, sy = 1;
  for (uint32_t i = 0; i < voxels; ++i) {
    int dx = 0, dy = 0, dz = 0;
    if (i == 0) dx = 1;
    else if (x + sx >= 0 && x + sx < side) dx = sx;
    else if (y + sy >= 0 && y + sy < side) { dy = sy; sx = -sx; }
    else { dz = 1; sx = -sx; sy = -sy; }
    x += dx; y += dy; z += dz;
    const uint16_t normal = uint16_t((i * 37) & 0x7ff);
    entries.push_back(uint8_t(dir_code(dx, dy, dz) << 3 | normal >> 8));
    entries.push_back(uint8_t(normal & 0xff));
    entries.push_back(uint8_t(10 + i % 200));
  }
  entries.push_back(uint8_t(core::kDirStop << 3));  // STOP (flag 8)
  entries.push_back(0);
  entries.push_back(0);
  const int zmax = z;

  Out o;
  const size_t file = o.open(core::kTagFile);
  { const size_t c = o.open(core::kTagVersion); o.f32(10.1f); o.close(c); }
  const size_t pal = o.open(core::kTagPaletteContainer);
  {
    const size_t c = o.open(core::kTagPaletteData);
    o.u8(10); o.u8(245);
    for (int i = 0; i < 256 * 3; ++i) o.u8(uint8_t(i));
    for (int i = 0; i < 24 * 256; ++i) o.u8(uint8_t(i));
    o.close(c);
  }
  o.close(pal);
  const size_t scene = o.open(core::kTagSceneContainer);
  { const size_t c = o.open(core::kTagObjectCounter); o.u32(1); o.close(c); }
  { const size_t c = o.open(core::kTagFrameCounter); o.u32(1); o.close(c); }
  const size_t obj = o.open(core::kTagObjectContainer);
  const size_t geo = o.open(core::kTagGeometryContainer);
  const size_t vox = o.open(core::kTagVoxelObject);
  const uint32_t len = uint32_t(core::kVoxelHeaderSize + entries.size() + core::kBlockPadding);
  o.u32(core::kFlagStop); o.u32(len); o.f32(upp); o.u32(4); o.u32(len - 1);
  const int ext_z = zmax + 1, ext_xy = voxels < uint32_t(side) ? int(voxels) : side;
  o.u16(uint16_t(ext_xy)); o.u16(uint16_t(voxels <= uint32_t(side) ? 1 : side)); o.u16(uint16_t(ext_z));
  o.u16(0); o.u16(0); o.u16(0);
  o.u16(uint16_t(-1)); o.u16(0); o.u16(0);  // start: one step before (0,0,0)
  o.u32(voxels + 1);
  o.b.insert(o.b.end(), entries.begin(), entries.end());
  for (int i = 0; i < 5; ++i) o.u8(0);
  o.close(vox);
  o.close(geo);
  const size_t anim = o.open(core::kTagAnimationContainer);
  { const size_t c = o.open(core::kTagObjectFlag); o.u8(0); o.close(c); }
  { const size_t c = o.open(core::kTagObjectLocation); o.f32(0); o.f32(0); o.f32(0); o.close(c); }
  { const size_t c = o.open(core::kTagObjectMatrix); for (int i = 0; i < 9; ++i) o.f32(i % 4 == 0 ? 1.f : 0.f); o.close(c); }
  o.close(anim);
  o.close(obj);
  o.close(scene);
  o.close(file);
  return o.b;
}

}  // namespace cvrsplat::bench
