#include "units/colour_tables.h"

namespace cvrsplat::units {

render::ColourTable tint_table(const render::ColourTable& shade, const GamePalette& pal, uint8_t k) {
  // The tinted colour depends only on the base index, so match each of the
  // 256 bases once. trunc(a·b/255.0) equals integer a·b/255 for a, b <= 255.
  std::array<uint8_t, 256> remap{};
  const Rgb& tint = pal.rgb[k];
  for (int base = 0; base < 256; ++base) {
    Rgb c{};
    for (int ch = 0; ch < 3; ++ch) c[ch] = static_cast<uint8_t>(pal.rgb[base][ch] * tint[ch] / 255);
    remap[base] = pal.nearest(c);
  }
  render::ColourTable out{};
  for (size_t i = 0; i < out.size(); ++i) out[i] = remap[shade[i]];
  return out;
}

render::ColourTable level_table() {
  render::ColourTable out{};  // 0x425781: table[L][c] = L
  for (int l = 0; l < core::kLevels; ++l)
    for (int c = 0; c < core::kColours; ++c) out[l * core::kColours + c] = static_cast<uint8_t>(l);
  return out;
}

render::ColourTable sheath_blend_table(const GamePalette& pal, uint8_t colour, int begin_percent, int end_percent) {
  render::ColourTable out{};
  const Rgb& to = pal.rgb[colour];
  // system.txt is untrusted: keep the percentages in 0..100 so the weights stay in range.
  begin_percent = begin_percent < 0 ? 0 : begin_percent > 100 ? 100 : begin_percent;
  end_percent = end_percent < 0 ? 0 : end_percent > 100 ? 100 : end_percent;
  for (int l = 0; l < core::kLevels; ++l) {
    // engine-units §2.3: p = ((24-L)*begin + L*end)/24, integer division.
    const int p = ((core::kLevels - l) * begin_percent + l * end_percent) / core::kLevels;
    for (int d = 0; d < core::kColours; ++d) {
      uint8_t v = static_cast<uint8_t>(d);
      if (d >= 10 && d < 246) {  // 0x5ec878(pal, colour, table, first 10, count 236, 100-p, p)
        Rgb c{};
        for (int ch = 0; ch < 3; ++ch) {
          c[ch] = static_cast<uint8_t>((pal.rgb[d][ch] * (100 - p) + to[ch] * p) / 100);  // INFERRED rounding
        }
        v = pal.nearest(c);
      }
      out[l * core::kColours + d] = v;
    }
  }
  return out;
}

ColourKeys colour_keys(const units::SystemColours& sys) {
  ColourKeys k;
  for (size_t f = 0; f < 8; ++f) k.faction[f] = units::SystemColours::game_index(sys.vehicle[f]);
  for (size_t a = 0; a < 4; ++a) k.armour[a] = units::SystemColours::game_index(sys.armour[a]);
  k.trans = units::SystemColours::game_index(sys.trans_colour);
  k.trans_begin = sys.trans_begin, k.trans_end = sys.trans_end;
  return k;
}

ColourKeys exe_default_colour_keys() {
  ColourKeys k;
  k.faction = {0x60, 0x69, 0x9c, 0x00, 0x55, 0x2f, 0x59, 0xe3};  // 0x4240e0
  return k;
}

UnitColours unit_colours(const core::Model& vbp, const GamePalette& pal, const ColourKeys& keys) {
  UnitColours out;
  for (size_t f = 0; f < 8; ++f) out.faction[f] = tint_table(vbp.shade, pal, keys.faction[f]);
  for (size_t a = 0; a < 4; ++a) out.armour[a] = tint_table(vbp.shade, pal, keys.armour[a]);
  out.level = level_table();
  out.sheath = sheath_blend_table(pal, keys.trans, keys.trans_begin, keys.trans_end);
  return out;
}

}  // namespace cvrsplat::units
