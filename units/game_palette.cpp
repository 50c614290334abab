#include "units/game_palette.h"

namespace cvrsplat::units {

const std::array<Rgb, 20>& windows_static_colours() {
  // engine-details §7: entries 0..9 then 246..255.
  static const std::array<Rgb, 20> kStatic = {{
      {0, 0, 0}, {128, 0, 0}, {0, 128, 0}, {128, 128, 0}, {0, 0, 128},
      {128, 0, 128}, {0, 128, 128}, {192, 192, 192}, {192, 220, 192}, {166, 202, 240},
      {255, 251, 240}, {160, 160, 164}, {128, 128, 128}, {255, 0, 0}, {0, 255, 0},
      {255, 255, 0}, {0, 0, 255}, {255, 0, 255}, {0, 255, 255}, {255, 255, 255},
  }};
  return kStatic;
}

GamePalette game_palette(const units::PcxPalette& pcx) {
  GamePalette p;
  const auto& st = windows_static_colours();
  for (int i = 0; i < 10; ++i) p.rgb[i] = st[i];
  for (int i = 0; i < 236; ++i) p.rgb[i + 10] = pcx.colours[i];  // game i+10 = PCX i
  for (int i = 0; i < 10; ++i) p.rgb[246 + i] = st[10 + i];
  return p;
}

uint8_t GamePalette::nearest(const Rgb& c) const {
  // 0x5ecee7: squared RGB distance over all 256 entries; strict < keeps the first minimum.
  int best = 0;
  int best_d = 1 << 30;
  for (int i = 0; i < 256; ++i) {
    const int dr = rgb[i][0] - c[0], dg = rgb[i][1] - c[1], db = rgb[i][2] - c[2];
    const int d = dr * dr + dg * dg + db * db;
    if (d < best_d) best_d = d, best = i;
  }
  return static_cast<uint8_t>(best);
}

}  // namespace cvrsplat::units
