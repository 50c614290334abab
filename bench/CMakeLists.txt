# Google Benchmark suite; `bench/run` does the full run and writes BENCHMARKS.md.
add_library(cvrsplat_benchutil STATIC util.cpp synthetic.cpp)
target_link_libraries(cvrsplat_benchutil PUBLIC cvrsplat_flags cvrsplat::units)
target_compile_definitions(cvrsplat_benchutil PRIVATE
  CVRSPLAT_DEFAULT_SMAC="${PROJECT_SOURCE_DIR}/../shared/testdata/smac")

add_executable(cvrsplat_bench bench_decode.cpp bench_splat.cpp bench_sheet.cpp bench_png.cpp)
target_compile_definitions(cvrsplat_bench PRIVATE
  CVRSPLAT_DEFAULT_VOXELS="${PROJECT_SOURCE_DIR}/../shared/testdata/voxels")
target_link_libraries(cvrsplat_bench PRIVATE cvrsplat_benchutil cvrsplat::units cvrsplat::import benchmark::benchmark benchmark::benchmark_main
  PNG::PNG)  # bench_png.cpp's libpng reference encoder
set_target_properties(cvrsplat_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Smoke run in the test suite so the benchmarks never rot (numbers come from bench/run).
if(CVRSPLAT_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND cvrsplat_bench --benchmark_min_time=0.001
           --benchmark_filter=synthetic/1000$|real/A.cvr|Splat/.*/A.cvr/z0/f0)
endif()
