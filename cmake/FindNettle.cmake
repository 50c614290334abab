# FindNettle: GNU Nettle (Debian 12 nettle-dev, 3.8), which ships a pkg-config
# file but no CMake config; only its SHA-256 is used (io/sha256.cpp). Defines
# the imported target Nettle::Nettle and Nettle_FOUND. Installed beside
# cvrsplatConfig.cmake, which finds it the same way: cvrsplat::io is a static
# library, so its consumers link libnettle themselves.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(PC_Nettle QUIET nettle)
endif()
find_path(Nettle_INCLUDE_DIR nettle/sha2.h HINTS ${PC_Nettle_INCLUDE_DIRS})
find_library(Nettle_LIBRARY NAMES nettle HINTS ${PC_Nettle_LIBRARY_DIRS})
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Nettle REQUIRED_VARS Nettle_LIBRARY Nettle_INCLUDE_DIR
                                  VERSION_VAR PC_Nettle_VERSION)
if(Nettle_FOUND AND NOT TARGET Nettle::Nettle)
  add_library(Nettle::Nettle UNKNOWN IMPORTED)
  set_target_properties(Nettle::Nettle PROPERTIES
    IMPORTED_LOCATION "${Nettle_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${Nettle_INCLUDE_DIR}")
endif()
mark_as_advanced(Nettle_INCLUDE_DIR Nettle_LIBRARY)
