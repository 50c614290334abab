# cvrsplat::io — files: PNG read (libpng) and write (libdeflate), RGBA and indexed; atomic and
# durable replacement of outputs, image comparison, SHA-256.
cvrsplat_library(io
  SOURCES atomic_file.cpp png_codec.cpp png_encode.cpp png_indexed.cpp png_palette.cpp png_rgba.cpp png_write.cpp image_diff.cpp sha256.cpp
  PUBLIC cvrsplat::render
  PRIVATE PNG::PNG Libdeflate::Libdeflate Nettle::Nettle)

# cvrsplat_io_oiio — any image format through OpenImageIO (io/image_read_oiio.h),
# for cvrsplat-diff and the tests only: not installed, and the CLI never links it
# (OpenImageIO maps ~250 shared libraries at start-up).
if(CVRSPLAT_BUILD_CLI OR CVRSPLAT_BUILD_TESTS)
  add_library(cvrsplat_io_oiio STATIC image_read_oiio.cpp)
  add_library(cvrsplat::io_oiio ALIAS cvrsplat_io_oiio)
  target_link_libraries(cvrsplat_io_oiio PUBLIC cvrsplat::io PRIVATE cvrsplat_flags OpenImageIO::OpenImageIO)
endif()
