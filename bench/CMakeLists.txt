add_executable(cvrsplat_bench bench_decode.cpp)
target_link_libraries(cvrsplat_bench PRIVATE cvrsplat::core benchmark::benchmark benchmark::benchmark_main)
