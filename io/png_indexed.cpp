// Indexed PNGs through libpng (io/png_io.h). libpng reports errors by
// longjmp, so each function that calls it with setjmp holds no C++ object
// with a destructor: buffers live in the callers, which own the png structs
// through a guard.
#include <png.h>

#include <algorithm>
#include <climits>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <utility>
#include <vector>

#include "core/cvr_read.h"  // read_file_bytes
#include "io/atomic_file.h"
#include "io/png_io.h"

namespace cvrsplat::io {
namespace {

constexpr uint32_t kMaxSide = 1u << 15;  // 32768: a sheet is far smaller; caps memory at 1 GiB

core::Error fail(const std::string& path, std::string what) { return {path, {}, 0, std::move(what)}; }

// Shared by the libpng callbacks: where bytes go or come from, and the last
// error message (a fixed buffer: filled inside libpng, read after longjmp).
struct IoState {
  std::vector<uint8_t>* out = nullptr;
  const uint8_t* in = nullptr;
  size_t in_size = 0, in_pos = 0;
  char message[256] = {};
};

void on_error(png_structp png, png_const_charp msg) {
  auto* st = static_cast<IoState*>(png_get_error_ptr(png));
  std::snprintf(st->message, sizeof st->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}  // benign (e.g. unknown chunks)

void on_write(png_structp png, png_bytep data, png_size_t n) {
  auto* st = static_cast<IoState*>(png_get_io_ptr(png));
  bool ok = true;
  try {
    st->out->insert(st->out->end(), data, data + n);
  } catch (...) {
    ok = false;
  }
  if (!ok) png_error(png, "out of memory while encoding");  // outside the handler: no live exception
}
void on_flush(png_structp) {}

void on_read(png_structp png, png_bytep data, png_size_t n) {
  auto* st = static_cast<IoState*>(png_get_io_ptr(png));
  if (st->in_size - st->in_pos < n) png_error(png, "file is truncated");
  std::memcpy(data, st->in + st->in_pos, n);
  st->in_pos += n;
}

// Owns a libpng read or write struct and its info struct.
struct PngGuard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  bool reading;
  PngGuard(IoState* st, bool read) : reading(read) {
    png = read ? png_create_read_struct(PNG_LIBPNG_VER_STRING, st, on_error, on_warning)
               : png_create_write_struct(PNG_LIBPNG_VER_STRING, st, on_error, on_warning);
    if (png) info = png_create_info_struct(png);
  }
  ~PngGuard() {
    if (reading) png_destroy_read_struct(&png, &info, nullptr);
    else png_destroy_write_struct(&png, &info);
  }
  PngGuard(const PngGuard&) = delete;
  PngGuard& operator=(const PngGuard&) = delete;
};

struct EncodeInput {
  uint32_t width, height;
  png_bytep* rows;
  png_color plte[256];
  png_byte trns[256];
  int num_trns;
  int level;
};

bool encode(png_structp png, png_infop info, const EncodeInput* in) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, in->width, in->height, 8, PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_PLTE(png, info, in->plte, 256);
  png_set_tRNS(png, info, in->trns, in->num_trns, nullptr);
  png_set_compression_level(png, in->level);
  png_write_info(png, info);
  png_write_image(png, in->rows);
  png_write_end(png, nullptr);
  return true;
}

struct Header {
  png_uint_32 width, height;
  int bit_depth, colour_type;
  png_color plte[256];
  int num_plte;
  png_byte trns[256];
  int num_trns;
};

bool read_header(png_structp png, png_infop info, Header* h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, kMaxSide, kMaxSide);
  png_read_info(png, info);
  int interlace = 0;
  png_get_IHDR(png, info, &h->width, &h->height, &h->bit_depth, &h->colour_type, &interlace,
               nullptr, nullptr);
  if (h->colour_type != PNG_COLOR_TYPE_PALETTE) return true;  // the caller reports it
  png_colorp plte = nullptr;
  h->num_plte = 0;
  if (png_get_PLTE(png, info, &plte, &h->num_plte) & PNG_INFO_PLTE)
    std::memcpy(h->plte, plte, sizeof(png_color) * static_cast<size_t>(std::min(h->num_plte, 256)));
  png_bytep trns = nullptr;
  h->num_trns = 0;
  if (png_get_tRNS(png, info, &trns, &h->num_trns, nullptr) & PNG_INFO_tRNS)
    std::memcpy(h->trns, trns, static_cast<size_t>(std::min(h->num_trns, 256)));
  if (h->bit_depth < 8) png_set_packing(png);  // one index per byte
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return true;
}

bool read_rows(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

}  // namespace

int pick_transparent_index(const render::ImageU8& indices, const render::ImageU8& coverage) {
  bool used[256] = {};
  for (int y = 0; y < indices.height(); ++y) {
    const uint8_t* ix = indices.row(y);
    const uint8_t* cv = coverage.row(y);
    for (int x = 0; x < indices.width(); ++x)
      if (cv[x]) used[ix[x]] = true;
  }
  for (int i = 0; i < 256; ++i)
    if (!used[i]) return i;
  return -1;
}

core::Status write_indexed_png(const std::string& path, const render::ImageU8& indices,
                               const render::ImageU8* coverage, const Palette& palette, int zlib_level) {
  const int w = indices.width(), h = indices.height();
  if (indices.empty()) return fail(path, "cannot write an empty image as PNG");
  if (coverage && (coverage->width() != w || coverage->height() != h))
    return fail(path, "coverage mask size differs from the index image");

  // Background index and the remap for drawn index-0 pixels (png_io.h).
  int transparent = 0;
  uint8_t zero_to = 0;
  if (coverage) {
    transparent = pick_transparent_index(indices, *coverage);
    if (transparent < 0) {
      transparent = 0;
      int best = INT_MAX;
      for (int j = 1; j < 256; ++j) {
        int d = 0;
        for (int c = 0; c < 3; ++c) d += (palette[j][c] - palette[0][c]) * (palette[j][c] - palette[0][c]);
        if (d < best) {
          best = d;
          zero_to = static_cast<uint8_t>(j);
        }
      }
    }
  }

  std::vector<uint8_t> pixels;
  std::vector<png_bytep> rows(static_cast<size_t>(h));
  if (coverage) {
    pixels.resize(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
      const uint8_t* ix = indices.row(y);
      const uint8_t* cv = coverage->row(y);
      uint8_t* dst = pixels.data() + static_cast<size_t>(y) * w;
      for (int x = 0; x < w; ++x)
        dst[x] = !cv[x] ? static_cast<uint8_t>(transparent)
                        : (ix[x] == 0 && transparent == 0 ? zero_to : ix[x]);
      rows[y] = dst;
    }
  } else {
    // libpng copies each row before filtering; it never writes through these.
    for (int y = 0; y < h; ++y) rows[y] = const_cast<png_bytep>(indices.row(y));
  }

  EncodeInput in{};
  in.width = static_cast<uint32_t>(w);
  in.height = static_cast<uint32_t>(h);
  in.rows = rows.data();
  for (int i = 0; i < 256; ++i) in.plte[i] = {palette[i][0], palette[i][1], palette[i][2]};
  std::fill(std::begin(in.trns), std::end(in.trns), png_byte{255});
  in.trns[transparent] = 0;
  in.num_trns = transparent + 1;  // entries past tRNS are opaque
  in.level = std::clamp(zlib_level, 0, 9);

  std::vector<uint8_t> bytes;
  bytes.reserve(static_cast<size_t>(w) * h / 2 + 1024);
  {
    IoState st;
    st.out = &bytes;
    PngGuard g(&st, false);
    if (!g.info) return fail(path, "cannot create a libpng writer");
    png_set_write_fn(g.png, &st, on_write, on_flush);
    if (!encode(g.png, g.info, &in)) return fail(path, std::string("PNG encode: ") + st.message);
  }
  return write_file_atomic(path, bytes);
}

core::Result<IndexedImage> read_indexed_png(const std::string& path) {
  auto bytes = core::read_file_bytes(path);
  if (!bytes) return bytes.error();
  if (bytes->size() < 8 || png_sig_cmp(bytes->data(), 0, 8) != 0) return fail(path, "not a PNG file");

  IoState st;
  st.in = bytes->data();
  st.in_size = bytes->size();
  PngGuard g(&st, true);
  if (!g.info) return fail(path, "cannot create a libpng reader");
  png_set_read_fn(g.png, &st, on_read);
  Header h{};
  if (!read_header(g.png, g.info, &h)) return fail(path, std::string("PNG: ") + st.message);
  if (h.colour_type != PNG_COLOR_TYPE_PALETTE)
    return fail(path, "not a palette PNG (colour type " + std::to_string(h.colour_type) +
                          "); use an RGBA read");

  IndexedImage out;
  for (int i = 0; i < std::min(h.num_plte, 256); ++i)
    out.palette[i] = {h.plte[i].red, h.plte[i].green, h.plte[i].blue};
  for (int i = 0; i < std::min(h.num_trns, 256); ++i) out.alpha[i] = h.trns[i];
  out.indices.resize(static_cast<int>(h.width), static_cast<int>(h.height));
  std::vector<png_bytep> rows(h.height);
  for (png_uint_32 y = 0; y < h.height; ++y) rows[y] = out.indices.row(static_cast<int>(y));
  if (!read_rows(g.png, g.info, rows.data())) return fail(path, std::string("PNG: ") + st.message);
  return out;
}

}  // namespace cvrsplat::io
