#include "units/pcx.h"

namespace cvrsplat::units {
namespace {

constexpr const char* kPcx = "PCX";  // the chunk path of every error: the file has no chunks

// The header bytes a 256-colour palette PCX must have (ZSoft's header layout).
struct HeaderByte {
  size_t at;
  uint8_t want;
  const char* what;
};
constexpr HeaderByte kHeaderBytes[] = {{0, 0x0A, "PCX manufacturer byte 0x0A"},
                                       {1, 5, "PCX version 5 (256-colour palette)"},
                                       {2, 1, "RLE encoding 1"},
                                       {3, 8, "8 bits per pixel"},
                                       {65, 1, "1 colour plane"}};

uint16_t u16_at(std::span<const uint8_t> b, size_t at) {
  return static_cast<uint16_t>(b[at] | (b[at + 1] << 8));
}

}  // namespace

core::Result<PcxPalette> read_pcx_palette(std::span<const uint8_t> bytes, const std::string& label) {
  // ZSoft PCX: 128-byte header, RLE pixels, then (version 5, 8 bpp) 0x0C and 768 bytes.
  if (bytes.size() < kPcxHeaderSize + kPcxPaletteTail)
    return core::make_error(core::ErrorKind::format, label, kPcx, 0,
                            "expected at least " + std::to_string(kPcxHeaderSize + kPcxPaletteTail) +
                                " bytes (header + 256-colour palette), found " +
                                std::to_string(bytes.size()));
  for (const HeaderByte& h : kHeaderBytes)
    if (bytes[h.at] != h.want)
      return core::make_error(core::ErrorKind::format, label, kPcx, h.at,
                              std::string("expected ") + h.what + ", found " + std::to_string(bytes[h.at]));
  const uint16_t xmin = u16_at(bytes, 4), ymin = u16_at(bytes, 6);
  const uint16_t xmax = u16_at(bytes, 8), ymax = u16_at(bytes, 10);
  if (xmax < xmin || ymax < ymin)
    return core::make_error(core::ErrorKind::format, label, kPcx, 4,
                            "expected xmin<=xmax and ymin<=ymax, found window (" + std::to_string(xmin) +
                                "," + std::to_string(ymin) + ")-(" + std::to_string(xmax) + "," +
                                std::to_string(ymax) + ")");
  const size_t marker = bytes.size() - kPcxPaletteTail;
  if (bytes[marker] != 0x0C)
    return core::make_error(
        core::ErrorKind::format, label, kPcx, marker,
        "expected palette marker 0x0C 769 bytes before the end, found " + std::to_string(bytes[marker]));
  PcxPalette out;
  out.width = static_cast<uint32_t>(xmax - xmin + 1);
  out.height = static_cast<uint32_t>(ymax - ymin + 1);
  for (size_t i = 0; i < 256; ++i)
    for (size_t ch = 0; ch < 3; ++ch) out.colours[i][ch] = bytes[marker + 1 + 3 * i + ch];
  return out;
}

}  // namespace cvrsplat::units
