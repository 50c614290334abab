# cvrsplat::import — MagicaVoxel .vox models into Models: the .vox reader,
# surface voxels and their normals, the game's 11-bit normal codes, and the
# OKLab palette and 24-level shade table builder.
cvrsplat_library(import
  SOURCES normal_code.cpp shade_palette.cpp voxel_normals.cpp vox_import.cpp
  PUBLIC cvrsplat::core)
