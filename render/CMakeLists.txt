# cvrsplat::render — a decoded Model and a ViewSpec to pixels: the game's view
# setup, light table and splat kernels (scalar reference + Highway dynamic
# dispatch), colour resolve, shadow, extent bounds and the warnings for a scene
# that would draw wrongly. Pure functions; links no image, JSON or file
# library. render/detail/ holds engine internals.
set(_sources light.cpp light_table.cpp camera.cpp prepare.cpp prepare_cache.cpp splat_scalar.cpp render.cpp shadow.cpp extent_bound.cpp
  screen_size.cpp stage_stats.cpp scene_warnings.cpp)
if(NOT CVRSPLAT_FORCE_SCALAR)
  list(APPEND _sources splat_hwy.cpp)
endif()
cvrsplat_library(render SOURCES ${_sources} PUBLIC cvrsplat::core Threads::Threads PRIVATE hwy::hwy)
# engine-details §4, §7: the per-view setup (and the shadow matrix) is float32
# without fused multiply-add.
set_source_files_properties(camera.cpp light.cpp prepare.cpp shadow.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
