#include "io/sha256.h"

#include <nettle/sha2.h>

#include "core/file_read.h"

#include <algorithm>
#include <vector>

namespace cvrsplat::io {
namespace {

std::string to_hex(const unsigned char* d, unsigned n) {
  static const char* digits = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (unsigned i = 0; i < n; ++i) {
    s[2 * i] = digits[d[i] >> 4];
    s[2 * i + 1] = digits[d[i] & 15];
  }
  return s;
}

}  // namespace

std::string sha256_hex(std::span<const uint8_t> bytes) {
  sha256_ctx ctx;
  sha256_init(&ctx);
  sha256_update(&ctx, bytes.size(), bytes.data());
  unsigned char digest[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, sizeof digest, digest);
  return to_hex(digest, sizeof digest);
}

std::string sha256_hex(std::string_view bytes) {
  return sha256_hex(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

core::Result<std::string> sha256_file(const std::string& path) {
  // A directory or FIFO fails here instead of blocking or reading garbage.
  CVRSPLAT_TRY(f, core::open_input(path));
  sha256_ctx ctx;
  sha256_init(&ctx);
  std::vector<unsigned char> block(1 << 16);
  for (uint64_t at = 0; at < f.size(); at += block.size()) {
    const size_t n = size_t(std::min<uint64_t>(block.size(), f.size() - at));
    CVRSPLAT_RETURN_IF_ERROR(f.read_at(at, std::span<uint8_t>(block.data(), n)));
    sha256_update(&ctx, n, block.data());
  }
  unsigned char digest[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, sizeof digest, digest);
  return to_hex(digest, sizeof digest);
}

}  // namespace cvrsplat::io
