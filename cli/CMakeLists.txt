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
add_executable(cvrsplat::cvrsplat ALIAS cvrsplat)
# `cvrsplat diff` of non-PNG formats (cli/cmd_diff.cpp runs it): the only
# executable that links OpenImageIO, so the CLI starts without its libraries.
add_executable(cvrsplat-diff diff_main.cpp diff_run.cpp)
target_link_libraries(cvrsplat-diff PRIVATE cvrsplat_flags cvrsplat::io_oiio CLI11::CLI11)
set_target_properties(cvrsplat-diff PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(cvrsplat cvrsplat-diff)  # `cvrsplat diff` of an EXR needs it beside the CLI
