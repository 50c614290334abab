// BM_Png/IMAGE/ENCODER: PNG encoding in memory (no file, no fsync) of real
// sheets (VI.cvr, Ni.cvr: the RGBA sheet and its indexed twin with its
// coverage; skipped with a message without the game folder) and of a
// synthetic model's sheets (bench/synthetic.h, 200k voxels, zoom 16), by today's encoder and by its predecessor in the
// same run. ENCODER is `zlibL`: libpng + zlib at level L, rows unfiltered,
// exactly the writer cvrsplat used before libdeflate (kept here as the
// reference); `deflateL`: io::encode_*_png at libdeflate level L (RGBA:
// truecolour, what --png-rgba writes); on the RGBA sheets also `paletteL`:
// the palette PNG made from the sheet's indexed twin
// (io::encode_rgba_png_as_palette, what `render` writes) and `countedL`:
// the palette found by counting the RGBA values
// (io::encode_rgba_png_counted, what the sheets' RGBA layers write).
// Counters: bytes (the PNG's size) and MB/s of raw pixels (width × height ×
// 4 for RGBA, × 1 for indices). bench/report.py adds the ratios to zlib6.
#include <benchmark/benchmark.h>
#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>

#include "bench/synthetic.h"
#include "bench/util.h"
#include "core/cvr_read.h"
#include "io/png_io.h"
#include "sheet/sheet.h"

namespace {

using namespace cvrsplat;

// How the RGBA sheet is written (the indexed sheet is always encode_indexed_png).
enum class RgbaWay { truecolour, twin, counted };

// One image to encode: the RGBA sheet, or the indexed one with its coverage.
struct PngCase {
  std::string name;
  bool indexed = false;
  std::shared_ptr<const sheet::Sheet> sheet;
  double raw_bytes() const {
    const double px = double(sheet->rgba.width()) * sheet->rgba.height();
    return indexed ? px : 4 * px;
  }
};

// The libpng writer of cvrsplat before libdeflate (io/png_codec.cpp at
// 62c47e8): same IHDR, PLTE (256 entries) and tRNS, rows unfiltered.
void on_write(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void on_flush(png_structp) {}

bool libpng_encode(const PngCase& c, int level, std::vector<uint8_t>& out) {
  const sheet::Sheet& s = *c.sheet;
  const int w = s.rgba.width(), h = s.rgba.height();
  // The indexed writer's coverage pass (io/png_indexed.cpp) is part of the work both pay.
  std::vector<uint8_t> px;
  std::vector<png_bytep> rows(static_cast<size_t>(h));
  if (c.indexed) {
    px.resize(size_t(w) * h);
    for (int y = 0; y < h; ++y) {
      const uint8_t* ix = s.index.row(y);
      const uint8_t* cv = s.coverage.row(y);
      uint8_t* d = px.data() + size_t(y) * w;
      for (int x = 0; x < w; ++x) d[x] = cv[x] ? ix[x] : 0;
      rows[y] = d;
    }
  } else {
    for (int y = 0; y < h; ++y) rows[y] = const_cast<png_bytep>(reinterpret_cast<const uint8_t*>(s.rgba.row(y)));
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, on_write, on_flush);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8,
               c.indexed ? PNG_COLOR_TYPE_PALETTE : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_color plte[256];
  png_byte trns[1] = {0};
  if (c.indexed) {
    for (int i = 0; i < 256; ++i) plte[i] = {s.palette[i][0], s.palette[i][1], s.palette[i][2]};
    png_set_PLTE(png, info, plte, 256);
    png_set_tRNS(png, info, trns, 1, nullptr);
  } else {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  }
  png_set_compression_level(png, level);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

core::Result<std::vector<uint8_t>> encode(const PngCase& c, RgbaWay way, int level) {
  const sheet::Sheet& s = *c.sheet;
  if (c.indexed) return io::encode_indexed_png(s.index, &s.coverage, s.palette, level);
  switch (way) {
    case RgbaWay::twin:
      return io::encode_rgba_png_as_palette(s.rgba, {s.index, s.coverage, s.palette}, level);
    case RgbaWay::counted:
      return io::encode_rgba_png_counted(s.rgba, level);
    case RgbaWay::truecolour:
      break;
  }
  return io::encode_rgba_png(s.rgba, level);
}

void run(benchmark::State& state, const PngCase& c, bool zlib, int level, RgbaWay way = RgbaWay::truecolour) {
  size_t bytes = 0;
  for (auto _ : state) {
    if (zlib) {
      std::vector<uint8_t> out;
      if (!libpng_encode(c, level, out)) return state.SkipWithError("libpng failed");
      bytes = out.size();
      benchmark::DoNotOptimize(out.data());
    } else {
      auto out = encode(c, way, level);
      if (!out) return state.SkipWithError(out.error().to_string().c_str());
      bytes = out->size();
      benchmark::DoNotOptimize(out->data());
    }
  }
  state.counters["bytes"] = double(bytes);
  state.counters["MB/s"] = benchmark::Counter(c.raw_bytes() / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(std::to_string(c.sheet->rgba.width()) + "x" + std::to_string(c.sheet->rgba.height()));
}

std::shared_ptr<const sheet::Sheet> make_sheet(const core::Model& model, int zoom,
                                               render::ColourPath colour = render::ColourPath::palette) {
  sheet::SheetSpec spec;
  spec.indexed = colour == render::ColourPath::palette;
  spec.view.zoom = zoom;
  spec.view.colour = colour;
  auto s = sheet::make_sheet(render::Scene::of(model), spec);
  if (!s) {
    std::fprintf(stderr, "bench_png: %s\n", s.error().to_string().c_str());
    std::exit(1);  // a broken benchmark, not a result
  }
  return std::make_shared<const sheet::Sheet>(std::move(s).value());
}

void register_image(const std::string& name, std::shared_ptr<const sheet::Sheet> s) {
  for (bool indexed : {false, true}) {
    PngCase c{name + (indexed ? "/indexed" : "/rgba"), indexed, s};
    for (int level : {1, 6})
      benchmark::RegisterBenchmark(("BM_Png/" + c.name + "/zlib" + std::to_string(level)).c_str(),
                                   [c, level](benchmark::State& st) { run(st, c, true, level); })
          ->Unit(benchmark::kMillisecond);
    auto add = [&c](const char* encoder, int level, RgbaWay way) {
      benchmark::RegisterBenchmark(("BM_Png/" + c.name + "/" + encoder + std::to_string(level)).c_str(),
                                   [c, level, way](benchmark::State& st) { run(st, c, false, level, way); })
          ->Unit(benchmark::kMillisecond);
    };
    for (int level : {0, 1, 2, 3, 4, 5, 6, 9, 12}) add("deflate", level, RgbaWay::truecolour);
    if (indexed) continue;
    for (int level : {1, 2, 3, 4, 5, 6, 9}) add("palette", level, RgbaWay::twin);
    for (int level : {1, 3, 6}) add("counted", level, RgbaWay::counted);
  }
}

// The 16-bit path's RGBA sheet (truecolour: its values do not fit a
// palette, the counted writer finds the 257th and falls back), and an
// all-zero image of its size: what libdeflate spends on the transparent
// field alone. zero_rows: the share of rows with no drawn pixel, the most a
// pre-pass that skipped whole zero rows could leave out.
void register_material(const std::string& name, std::shared_ptr<const sheet::Sheet> s) {
  size_t zero_rows = 0;
  for (int y = 0; y < s->rgba.height(); ++y) {
    const render::Rgba8* r = s->rgba.row(y);
    zero_rows += std::all_of(r, r + s->rgba.width(), [](const render::Rgba8& p) { return p.a == 0; });
  }
  const double share = double(zero_rows) / s->rgba.height();
  auto zeros = std::make_shared<sheet::Sheet>();
  zeros->rgba = render::ImageRgba8(s->rgba.width(), s->rgba.height());
  for (const auto& [image, sheet] : {std::pair{name + "/material", s}, std::pair{name + "/zeros", std::shared_ptr<const sheet::Sheet>(zeros)}}) {
    const PngCase c{image, false, sheet};
    auto add = [&c, share](const char* encoder, int level, RgbaWay way) {
      benchmark::RegisterBenchmark(("BM_Png/" + c.name + "/" + encoder + std::to_string(level)).c_str(),
                                   [c, level, way, share](benchmark::State& st) {
                                     run(st, c, false, level, way);
                                     st.counters["zero_rows"] = share;
                                   })
          ->Unit(benchmark::kMillisecond);
    };
    benchmark::RegisterBenchmark(("BM_Png/" + c.name + "/zlib6").c_str(),
                                 [c](benchmark::State& st) { run(st, c, true, 6); })
        ->Unit(benchmark::kMillisecond);
    for (int level : {1, 2, 3, 6}) add("deflate", level, RgbaWay::truecolour);
    add("counted", 3, RgbaWay::counted);
  }
}

int register_all() {
  bool any_real = false;
  for (const char* name : {"VI.cvr", "Ni.cvr"}) {
    const std::string path = bench::real_file(name);
    if (path.empty()) continue;
    auto m = core::load_cvr(path);
    if (!m) continue;
    register_image(name, make_sheet(*m, 0));
    register_material(name, make_sheet(*m, 0, render::ColourPath::material));
    any_real = true;
  }
  if (!any_real) std::fprintf(stderr, "bench_png: no real game files (set CVRSPLAT_SMAC): synthetic only\n");
  auto m = core::read_cvr(bench::serpentine_cvr(200000), "serpentine");
  if (!m) {
    std::fprintf(stderr, "bench_png: %s\n", m.error().to_string().c_str());
    std::exit(1);
  }
  register_image("synthetic", make_sheet(*m, 16));  // zoom 16: a sheet of the real ones' size
  return 0;
}
const int registered = register_all();

}  // namespace
