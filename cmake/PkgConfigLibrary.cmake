# cvrsplat_pkgconfig_library(<Name> MODULE <pkg-config module> HEADER <header> LIBRARY <lib name>)
# Finds a library that Debian ships with a pkg-config file but no CMake config (libdeflate,
# nettle): <Name>_FOUND, <Name>_INCLUDE_DIR, <Name>_LIBRARY and the imported target
# <Name>::<Name>. A macro, so that find_package sees the results in the Find module's scope.
# Installed with the package, beside the Find modules that call it.
macro(cvrsplat_pkgconfig_library name)
  cmake_parse_arguments(_cvrsplat_pc "" "MODULE;HEADER;LIBRARY" "" ${ARGN})
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(PC_${name} QUIET ${_cvrsplat_pc_MODULE})
  endif()
  find_path(${name}_INCLUDE_DIR ${_cvrsplat_pc_HEADER} HINTS ${PC_${name}_INCLUDE_DIRS})
  find_library(${name}_LIBRARY NAMES ${_cvrsplat_pc_LIBRARY} HINTS ${PC_${name}_LIBRARY_DIRS})
  include(FindPackageHandleStandardArgs)
  find_package_handle_standard_args(${name} REQUIRED_VARS ${name}_LIBRARY ${name}_INCLUDE_DIR
                                    VERSION_VAR PC_${name}_VERSION)
  if(${name}_FOUND AND NOT TARGET ${name}::${name})
    add_library(${name}::${name} UNKNOWN IMPORTED)
    set_target_properties(${name}::${name} PROPERTIES
      IMPORTED_LOCATION "${${name}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${${name}_INCLUDE_DIR}")
  endif()
  mark_as_advanced(${name}_INCLUDE_DIR ${name}_LIBRARY)
endmacro()
