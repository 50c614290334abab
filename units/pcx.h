// cvrsplat::units — the 256-colour palette of a PCX image (the game's PALETTE.PCX).
//
// read_pcx_palette validates the 128-byte PCX header (manufacturer 0x0A,
// version 5, RLE encoding 1, 8 bits per pixel, one plane, a non-empty
// window) and returns the image size and the 256 RGB colours stored after the
// 0x0C marker in the file's last 769 bytes. The pixels are not decoded: the
// game only uses this file for its palette (engine-units §2.1, engine-details §7).
// Bad input returns an Error naming the file, the byte offset and what was
// expected; nothing throws. Cost: O(1), no allocation beyond the result.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "core/result.h"

namespace cvrsplat::units {

using Rgb = std::array<uint8_t, 3>;

struct PcxPalette {
  uint32_t width = 0;   // xmax - xmin + 1
  uint32_t height = 0;  // ymax - ymin + 1
  std::array<Rgb, 256> colours{};
};

inline constexpr size_t kPcxHeaderSize = 128;
inline constexpr size_t kPcxPaletteTail = 769;  // 0x0C marker + 256 * RGB

core::Result<PcxPalette> read_pcx_palette(std::span<const uint8_t> bytes, const std::string& label = {});

}  // namespace cvrsplat::units
