# Warnings and sanitizer switches of this project's own targets, linked PRIVATE and never
# exported, so a consumer's build keeps its own flags:
#   cvrsplat_flags       the libraries, the CLI, the benchmarks and the fuzz targets;
#   cvrsplat_test_flags  the tests' own code (tests/).
# They differ only under CVRSPLAT_SANITIZE: UBSan instruments the code under test, not the test
# code. On GoogleTest's macro expansions it tripled a test file's compile time (test_sheet.cpp:
# 14 s of CPU with ASan alone, 34 s with ASan+UBSan), which was most of the test command's ASan
# stage; the libraries the tests call keep both sanitizers, and the test code keeps ASan.
add_library(cvrsplat_flags INTERFACE)
add_library(cvrsplat_test_flags INTERFACE)
foreach(flags cvrsplat_flags cvrsplat_test_flags)
  target_compile_options(${flags} INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${CVRSPLAT_WERROR}>:-Werror>)
  target_compile_definitions(${flags} INTERFACE CVRSPLAT_VERSION="${PROJECT_VERSION}")
endforeach()
if(CVRSPLAT_SANITIZE)
  target_compile_options(cvrsplat_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1)
  target_compile_options(cvrsplat_test_flags INTERFACE -fsanitize=address -fno-omit-frame-pointer -g1)
  target_link_options(cvrsplat_flags INTERFACE -fsanitize=address,undefined)
  target_link_options(cvrsplat_test_flags INTERFACE -fsanitize=address,undefined)
endif()
if(CVRSPLAT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CVRSPLAT_FUZZ needs clang (CC=clang-14 CXX=clang++-14)")
  endif()
  target_compile_options(cvrsplat_flags INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  target_link_options(cvrsplat_flags INTERFACE -fsanitize=address,undefined)
endif()
if(CVRSPLAT_TSAN)
  foreach(flags cvrsplat_flags cvrsplat_test_flags)
    target_compile_options(${flags} INTERFACE -fsanitize=thread -g1)
    target_link_options(${flags} INTERFACE -fsanitize=thread)
  endforeach()
endif()
