# cvrsplat::core — the .cvr format: the decoded Model, the chunk tree, the
# reader and writer, the voxel walk (scalar reference + Highway kernel), the
# checked input-file reader and the error values. No rendering, no images, no
# game folders.
cvrsplat_library(core SOURCES arena.cpp chunks.cpp error.cpp text.cpp model.cpp cvr_read.cpp file_read.cpp walk_scalar.cpp cvr_write.cpp)
if(CVRSPLAT_FORCE_SCALAR)
  # Public: core/walk.h and render/splat.h declare the SIMD kernels only without it.
  target_compile_definitions(cvrsplat_core PUBLIC CVRSPLAT_FORCE_SCALAR=1)
else()
  # The walk kernel (walk_hwy.cpp); walk.h is the one selection point.
  target_sources(cvrsplat_core PRIVATE walk_hwy.cpp)
  target_link_libraries(cvrsplat_core PRIVATE hwy::hwy)
endif()
