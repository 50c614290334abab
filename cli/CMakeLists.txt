add_executable(cvrsplat
  main.cpp
  cmd_info.cpp
  cmd_render.cpp
  cmd_sheet.cpp
  rows_columns.cpp
  view_options.cpp
  cmd_dump.cpp
  cmd_diff.cpp
  cmd_unit.cpp
  cmd_convert.cpp
  cmd_gallery.cpp
  help.cpp
)
target_link_libraries(cvrsplat PRIVATE cvrsplat_flags cvrsplat::units cvrsplat::import CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(cvrsplat PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(cvrsplat::cvrsplat ALIAS cvrsplat)
