# libFuzzer targets (clang only): configure with
#   CC=clang-14 CXX=clang++-14 cmake -B build-fuzz -DCVRSPLAT_FUZZ=ON
# Every library is built with -fsanitize=fuzzer-no-link,address,undefined by
# the top-level CMakeLists when CVRSPLAT_FUZZ is on.
function(cvrsplat_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cvrsplat::core cvrsplat_flags)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

cvrsplat_fuzzer(fuzz_decode fuzz_decode.cpp)
