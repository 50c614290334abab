#include "io/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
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
struct FileClose {
  void operator()(std::FILE* f) const { std::fclose(f); }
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
  std::unique_ptr<std::FILE, FileClose> f(std::fopen(path.c_str(), "rb"));
  if (!f) return core::Error{path, "", 0, std::string("cannot open file: ") + std::strerror(errno)};
  std::unique_ptr<EVP_MD_CTX, CtxFree> ctx(EVP_MD_CTX_new());
  if (!ctx || !EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr))
    return core::Error{path, "", 0, "cannot start SHA-256"};
  std::vector<unsigned char> block(1 << 16);
  size_t n;
  while ((n = std::fread(block.data(), 1, block.size(), f.get())) > 0)
    if (!EVP_DigestUpdate(ctx.get(), block.data(), n)) return core::Error{path, "", 0, "SHA-256 update failed"};
  if (std::ferror(f.get())) return core::Error{path, "", 0, std::string("read failed: ") + std::strerror(errno)};
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned len = 0;
  if (!EVP_DigestFinal_ex(ctx.get(), digest, &len)) return core::Error{path, "", 0, "SHA-256 final failed"};
  return to_hex(digest, len);
}

}  // namespace cvrsplat::io
