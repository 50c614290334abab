# libFuzzer targets (clang only): configure with
#   CC=clang-14 CXX=clang++-14 cmake -B build-fuzz -DCVRSPLAT_FUZZ=ON
# Every library is built with -fsanitize=fuzzer-no-link,address,undefined by
# cmake/CompilerFlags.cmake when CVRSPLAT_FUZZ is on. fuzz/run lists the
# targets from the cvrsplat_fuzzer lines below.
function(cvrsplat_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} cvrsplat_flags)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

cvrsplat_fuzzer(fuzz_decode fuzz_decode.cpp cvrsplat::core)
cvrsplat_fuzzer(fuzz_render fuzz_render.cpp cvrsplat::render)
cvrsplat_fuzzer(fuzz_vox fuzz_vox.cpp cvrsplat::import)
cvrsplat_fuzzer(fuzz_roundtrip fuzz_roundtrip.cpp cvrsplat::core)
