# Warnings and sanitizer switches of this project's own targets (cvrsplat_flags,
# linked PRIVATE and never exported, so a consumer's build keeps its own flags).
add_library(cvrsplat_flags INTERFACE)
target_compile_options(cvrsplat_flags INTERFACE -Wall -Wextra -Wpedantic)
if(CVRSPLAT_WERROR)
  target_compile_options(cvrsplat_flags INTERFACE -Werror)
endif()
target_compile_definitions(cvrsplat_flags INTERFACE
  CVRSPLAT_VERSION="${PROJECT_VERSION}")
if(CVRSPLAT_SANITIZE)
  target_compile_options(cvrsplat_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1)
  target_link_options(cvrsplat_flags INTERFACE -fsanitize=address,undefined)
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
  target_compile_options(cvrsplat_flags INTERFACE -fsanitize=thread -g1)
  target_link_options(cvrsplat_flags INTERFACE -fsanitize=thread)
endif()
