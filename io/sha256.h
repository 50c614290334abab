// cvrsplat::io — SHA-256 digests as lowercase hex (64 characters).
//
// Computed by GNU Nettle (SHA extensions where the CPU has them). sha256_file streams the file in
// fixed-size blocks (constant memory) and returns an Error naming the path
// when it cannot be opened or read. Used for the hash manifests of renders
// (golden/ and engine-refs' manifest.json hash raw index buffers).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/result.h"

namespace cvrsplat::io {

std::string sha256_hex(std::span<const uint8_t> bytes);
std::string sha256_hex(std::string_view bytes);
core::Result<std::string> sha256_file(const std::string& path);

}  // namespace cvrsplat::io
