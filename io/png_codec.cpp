// PNG decoding through libpng (io/png_codec.h; encoding is io/png_encode.cpp). libpng reports errors by
// longjmp, so each function here that calls it under setjmp holds no C++
// object with a destructor: buffers live in the callers, which own the png
// structs through a guard.
#include "io/png_codec.h"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

#include "core/cvr_read.h"  // read_file_bytes

namespace cvrsplat::io {
namespace {

// Shared by the libpng callbacks: where bytes come from, and the last
// error message (a fixed buffer: filled inside libpng, read after longjmp).
struct IoState {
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

void on_read(png_structp png, png_bytep data, png_size_t n) {
  auto* st = static_cast<IoState*>(png_get_io_ptr(png));
  if (st->in_size - st->in_pos < n) png_error(png, "file is truncated");
  std::memcpy(data, st->in + st->in_pos, n);
  st->in_pos += n;
}

// Owns a libpng read struct and its info struct.
struct PngGuard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  explicit PngGuard(IoState* st) {
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, st, on_error, on_warning);
    if (png) info = png_create_info_struct(png);
  }
  ~PngGuard() { png_destroy_read_struct(&png, &info, nullptr); }
  PngGuard(const PngGuard&) = delete;
  PngGuard& operator=(const PngGuard&) = delete;
};

struct Header {
  png_uint_32 width, height;
  int bit_depth, colour_type;
  png_color plte[256];
  int num_plte;
  png_byte trns[256];
  int num_trns;
};

bool read_header(png_structp png, png_infop info, PngDecodeMode mode, Header* h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, kPngMaxSide, kPngMaxSide);
  png_read_info(png, info);
  int interlace = 0;
  png_get_IHDR(png, info, &h->width, &h->height, &h->bit_depth, &h->colour_type, &interlace,
               nullptr, nullptr);
  if (mode == PngDecodeMode::indices) {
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
  } else {
    // Every layout to 8-bit RGBA: palettes and low bit depths expanded, tRNS
    // to an alpha channel, 16-bit scaled with rounding, grey to RGB, opaque
    // alpha added where the file has none. No gamma: pixels stay as stored.
    png_set_expand(png);
    png_set_scale_16(png);
    png_set_gray_to_rgb(png);
    png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  }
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

bool has_png_signature(std::span<const uint8_t> bytes) {
  return bytes.size() >= 8 && png_sig_cmp(bytes.data(), 0, 8) == 0;
}

FileKind sniff_png_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return FileKind::unreadable;  // never blocks on a FIFO
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return FileKind::unreadable;
  uint8_t head[8] = {};
  ssize_t n;
  do n = ::read(fd, head, sizeof head);
  while (n < 0 && errno == EINTR);
  ::close(fd);
  if (n < 0) return FileKind::unreadable;
  return has_png_signature({head, size_t(n)}) ? FileKind::png : FileKind::other;
}

core::Result<PngDecoded> decode_png_file(const std::string& path, PngDecodeMode mode) {
  CVRSPLAT_TRY(bytes, core::read_file_bytes(path));
  return decode_png(bytes, mode, core::input_label(path));  // "<stdin>" for "-"
}

core::Result<PngDecoded> decode_png(std::span<const uint8_t> bytes, PngDecodeMode mode,
                                    const std::string& what) {
  if (!has_png_signature(bytes)) return core::make_error(core::ErrorKind::format, what, "not a PNG file");
  IoState st;
  st.in = bytes.data();
  st.in_size = bytes.size();
  PngGuard g(&st);
  if (!g.info) return core::make_error(core::ErrorKind::io, what, "cannot create a libpng reader");
  png_set_read_fn(g.png, &st, on_read);
  Header h{};
  if (!read_header(g.png, g.info, mode, &h))
    return core::make_error(core::ErrorKind::format, what, std::string("PNG: ") + st.message);
  if (mode == PngDecodeMode::indices && h.colour_type != PNG_COLOR_TYPE_PALETTE)
    return core::make_error(
        core::ErrorKind::format, what,
        "not a palette PNG (colour type " + std::to_string(h.colour_type) + "); use an RGBA read");
  PngDecoded out;
  out.width = h.width;
  out.height = h.height;
  out.channels = mode == PngDecodeMode::indices ? 1 : 4;
  if (png_get_rowbytes(g.png, g.info) != size_t(h.width) * size_t(out.channels))
    return core::make_error(core::ErrorKind::format, what, "unexpected PNG row layout");
  if (mode == PngDecodeMode::indices) {
    out.trns.fill(255);
    for (int i = 0; i < std::min(h.num_plte, 256); ++i)
      out.plte[i] = {h.plte[i].red, h.plte[i].green, h.plte[i].blue};
    for (int i = 0; i < std::min(h.num_trns, 256); ++i) out.trns[i] = h.trns[i];
  }
  const size_t row_bytes = size_t(h.width) * size_t(out.channels);
  out.pixels.resize(row_bytes * h.height);
  std::vector<png_bytep> rows(h.height);
  for (png_uint_32 y = 0; y < h.height; ++y) rows[y] = out.pixels.data() + row_bytes * y;
  if (!read_rows(g.png, g.info, rows.data()))
    return core::make_error(core::ErrorKind::format, what, std::string("PNG: ") + st.message);
  return out;
}

}  // namespace cvrsplat::io
