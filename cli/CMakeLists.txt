add_executable(cvrsplat
  main.cpp
  cmd_info.cpp
  cmd_render.cpp
  cmd_sheet.cpp
  rows_columns.cpp
  view_options.cpp
  cmd_dump.cpp
  cmd_diff.cpp
  diff_run.cpp
  cmd_unit.cpp
  cmd_convert.cpp
  cmd_gallery.cpp
  help.cpp
  console.cpp
  hwy_timer.cpp
)
target_link_libraries(cvrsplat PRIVATE cvrsplat_flags cvrsplat::units cvrsplat::import CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(cvrsplat PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# CLI11 is header-only and every command's file includes it (cli/commands.h): one precompiled
# header instead of parsing it in each of the files, which was most of the CLI's compile time.
target_precompile_headers(cvrsplat PRIVATE <CLI/CLI.hpp>)
# The files in two unity batches (one per CI core): CLI11 2.1 defines its validators as const
# objects at namespace scope, so each file including it compiles and initialises its own copies
# (~125 KB of code at -O3, 725 KB under ASan+UBSan, 5-9 s of CPU per file even with the PCH).
set_target_properties(cvrsplat PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
add_executable(cvrsplat::cvrsplat ALIAS cvrsplat)
# `cvrsplat diff` of non-PNG formats (cli/cmd_diff.cpp runs it): the only
# executable that links OpenImageIO, so the CLI starts without its libraries.
add_executable(cvrsplat-diff diff_main.cpp diff_run.cpp)
target_link_libraries(cvrsplat-diff PRIVATE cvrsplat_flags cvrsplat::io_oiio CLI11::CLI11)
set_target_properties(cvrsplat-diff PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(cvrsplat cvrsplat-diff)  # `cvrsplat diff` of an EXR needs it beside the CLI
