# cvrsplat::render — filled by the renderer issue.
add_library(cvrsplat_render INTERFACE)
add_library(cvrsplat::render ALIAS cvrsplat_render)
target_link_libraries(cvrsplat_render INTERFACE cvrsplat::core)
