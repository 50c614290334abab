# cvrsplat::sheet — sprite sheets: facings × frames layout, shadow and
# composite layers, TexturePacker metadata, recipes (assemblies of parts),
# sheet jobs and the parallel batch runner.
cvrsplat_library(sheet
  SOURCES sheet.cpp sheet_compose.cpp sheet_layout.cpp sheet_meta.cpp sheet_job.cpp recipe.cpp batch.cpp
    gallery.cpp ${CMAKE_CURRENT_BINARY_DIR}/gallery_page.cpp
  PUBLIC cvrsplat::render cvrsplat::io
  PRIVATE nlohmann_json::nlohmann_json)
# The gallery's page template (docs/sheets.md#the-gallery), embedded as a string; CMake
# re-runs when it changes.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/gallery.html CVRSPLAT_GALLERY_HTML)
configure_file(gallery_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/gallery_page.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gallery.html)
