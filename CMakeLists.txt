cmake_minimum_required(VERSION 3.25)
project(cvrsplat VERSION 0.1.0 LANGUAGES C CXX)

# Tests, benchmarks, fuzzers and the CLI are built only when cvrsplat is the
# top-level project; through add_subdirectory or FetchContent a consumer gets
# the libraries alone and none of their tools' dependencies (CLI11, GTest...).
if(PROJECT_IS_TOP_LEVEL)
  # Release unless asked otherwise: the renderer is a hot loop and the tests
  # render every real file many times.
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)

option(CVRSPLAT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CVRSPLAT_TSAN "Build with ThreadSanitizer" OFF)
option(CVRSPLAT_FORCE_SCALAR "Compile only the scalar reference kernels (no SIMD dispatch)" OFF)
option(CVRSPLAT_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(CVRSPLAT_BUILD_CLI "Build the cvrsplat command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(CVRSPLAT_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(CVRSPLAT_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(CVRSPLAT_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(CVRSPLAT_INSTALL "Generate the install rules and the cvrsplat CMake package" ${PROJECT_IS_TOP_LEVEL})

include(GNUInstallDirs)
include(cmake/CompilerFlags.cmake)
include(cmake/CvrsplatLibrary.cmake)
include(cmake/Dependencies.cmake)
include(cmake/CvrsplatSheets.cmake)

add_subdirectory(core)
add_subdirectory(import)
add_subdirectory(render)
add_subdirectory(io)
add_subdirectory(sheet)
add_subdirectory(units)
if(CVRSPLAT_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(CVRSPLAT_INSTALL)
  include(cmake/Install.cmake)
endif()

if(CVRSPLAT_FUZZ)
  add_subdirectory(fuzz)
endif()
if(CVRSPLAT_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
if(CVRSPLAT_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()

# .ci/check-setup: list the files the imported targets reference (cmake/DumpImported.cmake).
if(CVRSPLAT_DUMP_IMPORTED)
  include(cmake/DumpImported.cmake)
  cvrsplat_dump_imported("${CVRSPLAT_DUMP_IMPORTED}")
endif()
