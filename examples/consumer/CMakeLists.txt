# A separate project that uses an installed cvrsplat (.ci/consumer builds it):
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(cvrsplat_consumer LANGUAGES CXX)
set(MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../golden/inputs" CACHE PATH "folder of turret.cvr and cube.cvr")

find_package(cvrsplat 0.1 CONFIG REQUIRED)

# The library: decode a bundled model, draw its sheet, check a pixel.
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cvrsplat::sheet)

# Build-time sheets: one sheet per model, rebuilt only when its input changes.
cvrsplat_add_sheets(TARGET consumer_sheets OUTPUT_DIR ${CMAKE_BINARY_DIR}/sheets
  FILES ${MODELS_DIR}/turret.cvr ${MODELS_DIR}/cube.cvr
  OPTIONS --shadow)
