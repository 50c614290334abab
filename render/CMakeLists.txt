# cvrsplat::render — everything that turns a decoded model into pixels and
# files: the game's view setup, light table and splat kernels (scalar
# reference + Highway dynamic dispatch), colour resolve, shadow, sprite sheets
# and their metadata, the parallel batch runner, PNG I/O and image comparison,
# and the game's unit builder (render/units/).
set(CVRSPLAT_RENDER_SOURCES
  # the renderer (docs/render.md)
  light_table.cpp
  camera.cpp
  prepare.cpp
  splat_scalar.cpp
  render.cpp
  # images and files
  atomic_file.cpp
  png_indexed.cpp
  png_rgba.cpp
  image_diff.cpp
  # sprite sheets and batch (docs/sheets.md)
  shadow.cpp
  extent_bound.cpp
  sheet.cpp
  sheet_layout.cpp
  sheet_meta.cpp
  sheet_job.cpp
  recipe.cpp
  batch.cpp
  # the game's units (docs/units.md)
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
if(NOT CVRSPLAT_FORCE_SCALAR)
  list(APPEND CVRSPLAT_RENDER_SOURCES splat_hwy.cpp)
endif()
add_library(cvrsplat_render ${CVRSPLAT_RENDER_SOURCES})
add_library(cvrsplat::render ALIAS cvrsplat_render)
target_link_libraries(cvrsplat_render
  PUBLIC cvrsplat::core glm::glm hwy::hwy Threads::Threads
  PRIVATE OpenImageIO::OpenImageIO PNG::PNG nlohmann_json::nlohmann_json)
# engine-details §4, §7: the per-view setup (and the shadow matrix) is float32
# without fused multiply-add.
set_source_files_properties(camera.cpp prepare.cpp shadow.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
