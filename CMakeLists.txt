cmake_minimum_required(VERSION 3.25)
project(cvrsplat VERSION 0.1.0 LANGUAGES C CXX)

# Release unless asked otherwise: the renderer is a hot loop and the tests
# render every real file many times.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CVRSPLAT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CVRSPLAT_TSAN "Build with ThreadSanitizer" OFF)
option(CVRSPLAT_FORCE_SCALAR "Compile only the scalar reference kernels (no SIMD dispatch)" OFF)
option(CVRSPLAT_BUILD_TESTS "Build the tests" ON)
option(CVRSPLAT_BUILD_BENCH "Build the benchmarks" ON)
option(CVRSPLAT_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

include(cmake/CompilerFlags.cmake)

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
find_package(glm CONFIG REQUIRED)
find_package(hwy CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(cli)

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
