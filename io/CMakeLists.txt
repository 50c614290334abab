# cvrsplat::io — files: PNG read/write (RGBA and indexed), atomic replacement
# of outputs, image comparison, SHA-256.
cvrsplat_library(io
  SOURCES atomic_file.cpp png_indexed.cpp png_rgba.cpp image_diff.cpp sha256.cpp
  PUBLIC cvrsplat::render
  PRIVATE OpenImageIO::OpenImageIO PNG::PNG OpenSSL::Crypto)
