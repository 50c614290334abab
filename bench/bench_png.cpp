// BM_Png/IMAGE/ENCODER: PNG encoding in memory (no file, no fsync) of real
// sheets (VI.cvr, Ni.cvr: the RGBA sheet and its indexed twin with its
// coverage; skipped with a message without the game folder) and of a
// synthetic model's sheets (bench/synthetic.h, 200k voxels, zoom 16), by today's encoder and by its predecessor in the
// same run. ENCODER is `zlibL`: libpng + zlib at level L, rows unfiltered,
// exactly the writer cvrsplat used before libdeflate (kept here as the
// reference); or `deflateL`: io::encode_*_png at libdeflate level L.
// Counters: bytes (the PNG's size) and MB/s of raw pixels (width × height ×
// 4 for RGBA, × 1 for indices). bench/report.py adds the ratios to zlib6.
#include <benchmark/benchmark.h>
#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "bench/synthetic.h"
#include "bench/util.h"
#include "core/cvr_read.h"
#include "io/png_io.h"
#include "sheet/sheet.h"

namespace {

using namespace cvrsplat;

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

void run(benchmark::State& state, const PngCase& c, bool zlib, int level) {
  size_t bytes = 0;
  for (auto _ : state) {
    if (zlib) {
      std::vector<uint8_t> out;
      if (!libpng_encode(c, level, out)) return state.SkipWithError("libpng failed");
      bytes = out.size();
      benchmark::DoNotOptimize(out.data());
    } else {
      auto out = c.indexed ? io::encode_indexed_png(c.sheet->index, &c.sheet->coverage, c.sheet->palette, level)
                           : io::encode_rgba_png(c.sheet->rgba, level);
      if (!out) return state.SkipWithError(out.error().to_string().c_str());
      bytes = out->size();
      benchmark::DoNotOptimize(out->data());
    }
  }
  state.counters["bytes"] = double(bytes);
  state.counters["MB/s"] = benchmark::Counter(c.raw_bytes() / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(std::to_string(c.sheet->rgba.width()) + "x" + std::to_string(c.sheet->rgba.height()));
}

std::shared_ptr<const sheet::Sheet> make_sheet(const core::Model& model, int zoom) {
  sheet::SheetSpec spec;
  spec.indexed = true;
  spec.view.zoom = zoom;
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
    for (int level : {0, 1, 2, 3, 4, 5, 6, 9, 12})
      benchmark::RegisterBenchmark(("BM_Png/" + c.name + "/deflate" + std::to_string(level)).c_str(),
                                   [c, level](benchmark::State& st) { run(st, c, false, level); })
          ->Unit(benchmark::kMillisecond);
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
