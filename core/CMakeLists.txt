add_library(cvrsplat_core
  chunks.cpp
  error.cpp
  model.cpp
  cvr_read.cpp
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
find_package(OpenSSL REQUIRED)
target_link_libraries(cvrsplat_core PRIVATE OpenSSL::Crypto)  # sha256.cpp
