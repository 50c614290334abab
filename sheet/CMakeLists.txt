# cvrsplat::sheet — sprite sheets: facings × frames layout, shadow and
# composite layers, TexturePacker metadata, recipes (assemblies of parts),
# sheet jobs and the parallel batch runner.
cvrsplat_library(sheet
  SOURCES sheet.cpp sheet_compose.cpp sheet_layout.cpp sheet_meta.cpp sheet_job.cpp recipe.cpp batch.cpp
  PUBLIC cvrsplat::render cvrsplat::io
  PRIVATE nlohmann_json::nlohmann_json)
