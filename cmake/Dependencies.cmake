# The libraries' dependencies, all Debian 12 packages (.ci/setup installs them).
# cmake/cvrsplatConfig.cmake.in repeats the exported ones with find_dependency.
find_package(hwy CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(PNG REQUIRED)  # decoding; encoding is libdeflate's (io/png_encode.cpp)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_LIST_DIR})
find_package(Libdeflate REQUIRED)  # cmake/FindLibdeflate.cmake: Debian's package has no CMake config
# SHA-256 through Nettle, not OpenSSL: as fast here (both use the SHA extensions), and
# libnettle (0.3 MB) maps in a fraction of libcrypto's (4.7 MB, ~18k relocations) start-up.
find_package(Nettle REQUIRED)  # cmake/FindNettle.cmake: no CMake config in Debian's package
find_package(Threads REQUIRED)
# OpenImageIO: only for cvrsplat-diff (non-PNG `diff`) and the tests' independent PNG reader
# (io/image_read_oiio.h); no library of the package uses it.
if(CVRSPLAT_BUILD_CLI OR CVRSPLAT_BUILD_TESTS)
find_package(OpenImageIO CONFIG REQUIRED)
# Debian 12's OpenImageIO config lists /usr/include/opencv4 (an optional
# dependency) even when OpenCV is not installed, and CMake refuses a missing
# include path; drop include dirs that do not exist rather than pull in OpenCV.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_oiio_inc OpenImageIO::OpenImageIO ${_prop})
  if(_oiio_inc)
    set(_oiio_keep)
    foreach(_d IN LISTS _oiio_inc)
      if(EXISTS "${_d}" OR _d MATCHES "^\\$<")
        list(APPEND _oiio_keep "${_d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_oiio_keep}")
  endif()
endforeach()
endif()
if(CVRSPLAT_BUILD_CLI)
  find_package(CLI11 CONFIG REQUIRED)
endif()
