add_library(cvrsplat_core
  chunks.cpp
  error.cpp
  model.cpp
  cvr_read.cpp
  walk_scalar.cpp
  sha256.cpp
  pcx.cpp
  game_text.cpp
  game_dir.cpp
  cvr_write.cpp
  normal_code.cpp
  shade_palette.cpp
  voxel_normals.cpp
  vox_import.cpp
)
add_library(cvrsplat::core ALIAS cvrsplat_core)
target_include_directories(cvrsplat_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cvrsplat_core PUBLIC cvrsplat_flags)
if(NOT CVRSPLAT_FORCE_SCALAR)
  # The walk kernel (walk_hwy.cpp); walk.h is the one selection point.
  target_sources(cvrsplat_core PRIVATE walk_hwy.cpp)
  target_link_libraries(cvrsplat_core PRIVATE hwy::hwy)
endif()
find_package(OpenSSL REQUIRED)
target_link_libraries(cvrsplat_core PRIVATE OpenSSL::Crypto)  # sha256.cpp
