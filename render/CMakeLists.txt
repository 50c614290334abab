# cvrsplat::render — the game's renderer: view setup, light table, splat
# kernels (scalar reference + Highway dynamic dispatch), colour resolve.
set(CVRSPLAT_RENDER_SOURCES
  light_table.cpp
  camera.cpp
  prepare.cpp
  splat_scalar.cpp
  render.cpp
)
if(NOT CVRSPLAT_FORCE_SCALAR)
  list(APPEND CVRSPLAT_RENDER_SOURCES splat_hwy.cpp)
endif()
add_library(cvrsplat_render ${CVRSPLAT_RENDER_SOURCES})
add_library(cvrsplat::render ALIAS cvrsplat_render)
target_link_libraries(cvrsplat_render PUBLIC cvrsplat::core cvrsplat::imageio glm::glm hwy::hwy)
# engine-details §7: the per-view setup is float32 without fused multiply-add.
set_source_files_properties(camera.cpp prepare.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

# cvrsplat::sheet — sprite sheets (layout, shadow, metadata, files), unit
# recipes and the parallel batch runner (issue 4).
add_library(cvrsplat_sheet
  shadow.cpp
  sheet.cpp
  sheet_layout.cpp
  sheet_meta.cpp
  sheet_job.cpp
  recipe.cpp
  batch.cpp
)
add_library(cvrsplat::sheet ALIAS cvrsplat_sheet)
target_link_libraries(cvrsplat_sheet PUBLIC cvrsplat::render Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
# engine-details §4, §7: the shadow matrix is float32 setup like camera.cpp.
set_source_files_properties(shadow.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")


# cvrsplat::imageio — image buffers, PNG read/write, atomic output files,
# image comparison. Separate so cvrsplat::render (and tests) link it.
add_library(cvrsplat_imageio
  atomic_file.cpp
  png_indexed.cpp
  png_rgba.cpp
  image_diff.cpp
)
add_library(cvrsplat::imageio ALIAS cvrsplat_imageio)
target_link_libraries(cvrsplat_imageio PUBLIC cvrsplat::core PRIVATE OpenImageIO::OpenImageIO PNG::PNG)
# Debian 12's OpenImageIO target lists /usr/include/opencv4, which exists only
# with libopencv-dev installed; CMake refuses a missing include path, so drop it.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}" INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "")

# cvrsplat::units — the game's units (issue 9): palette, faction/armour tables,
# the vehicle builder's part lists, their scenes and sheet jobs (docs/units.md).
add_library(cvrsplat_units
  units/game_palette.cpp
  units/colour_tables.cpp
  units/components.cpp
  units/unit_parts.cpp
  units/unit_tables.cpp
  units/unit_builder.cpp
  units/unit_assets.cpp
  units/unit_catalogue.cpp
  units/unit_scene.cpp
  units/unit_json.cpp
  units/unit_sheet_job.cpp
)
add_library(cvrsplat::units ALIAS cvrsplat_units)
target_link_libraries(cvrsplat_units PUBLIC cvrsplat::core cvrsplat::render cvrsplat::sheet
  PRIVATE nlohmann_json::nlohmann_json)
