# cvrsplat::render — filled by the renderer issue.
add_library(cvrsplat_render INTERFACE)
add_library(cvrsplat::render ALIAS cvrsplat_render)
target_link_libraries(cvrsplat_render INTERFACE cvrsplat::core)

# cvrsplat::imageio — image buffers, PNG read/write, atomic output files,
# image comparison. Separate so cvrsplat::render (and tests) link it.
add_library(cvrsplat_imageio
  atomic_file.cpp
  png_indexed.cpp
  png_rgba.cpp
)
add_library(cvrsplat::imageio ALIAS cvrsplat_imageio)
target_link_libraries(cvrsplat_imageio PUBLIC cvrsplat::core PRIVATE OpenImageIO::OpenImageIO PNG::PNG)
# Debian 12's OpenImageIO target lists /usr/include/opencv4, which exists only
# with libopencv-dev installed; CMake refuses a missing include path, so drop it.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}" INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "")
