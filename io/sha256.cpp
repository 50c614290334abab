#include "io/sha256.h"

#include <openssl/evp.h>

#include "core/file_read.h"

#include <algorithm>
#include <memory>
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

struct CtxFree {
  void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
};

}  // namespace

std::string sha256_hex(std::span<const uint8_t> bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned len = 0;
  // One-shot digest; it fails only on allocation failure inside OpenSSL.
  if (!EVP_Digest(bytes.data(), bytes.size(), digest, &len, EVP_sha256(), nullptr)) return {};
  return to_hex(digest, len);
}

std::string sha256_hex(std::string_view bytes) {
  return sha256_hex(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

core::Result<std::string> sha256_file(const std::string& path) {
  auto f = core::open_input(path);  // a directory or FIFO fails here instead of blocking or reading garbage
  if (!f) return f.error();
  std::unique_ptr<EVP_MD_CTX, CtxFree> ctx(EVP_MD_CTX_new());
  if (!ctx || !EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr))
    return core::Error{path, "", 0, "cannot start SHA-256"};
  std::vector<unsigned char> block(1 << 16);
  for (uint64_t at = 0; at < f->size(); at += block.size()) {
    const size_t n = size_t(std::min<uint64_t>(block.size(), f->size() - at));
    if (auto s = f->read_at(at, std::span<uint8_t>(block.data(), n)); !s) return s.error();
    if (!EVP_DigestUpdate(ctx.get(), block.data(), n)) return core::Error{path, "", 0, "SHA-256 update failed"};
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned len = 0;
  if (!EVP_DigestFinal_ex(ctx.get(), digest, &len)) return core::Error{path, "", 0, "SHA-256 final failed"};
  return to_hex(digest, len);
}

}  // namespace cvrsplat::io
