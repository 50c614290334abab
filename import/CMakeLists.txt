# cvrsplat::import — MagicaVoxel .vox models into Models: the .vox reader,
# surface voxels and their normals, the game's 11-bit normal codes, and the
# OKLab palette and 24-level shade table builder; and the way back: .cvr →
# .vox plus the .cvrmeta.json sidecar, and .vox + sidecar → the unit.
cvrsplat_library(import
  SOURCES normal_code.cpp shade_palette.cpp voxel_normals.cpp vox_import.cpp
          cvr_meta.cpp vox_export.cpp vox_rebuild.cpp
  PUBLIC cvrsplat::core
  PRIVATE nlohmann_json::nlohmann_json)
