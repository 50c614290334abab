# cvrsplat::units — the game's units: alpha.txt/system.txt and palette.pcx
# readers, the game folder, the vehicle builder's part lists and colour
# tables, unit scenes, unit.json and unit sheet jobs (docs/units.md).
cvrsplat_library(units
  SOURCES game_text.cpp game_dir.cpp pcx.cpp
    game_palette.cpp colour_tables.cpp components.cpp unit_parts.cpp unit_tables.cpp unit_builder.cpp
    unit_assets.cpp unit_catalogue.cpp unit_scene.cpp unit_json.cpp unit_sheet_job.cpp drawn_sheets.cpp
  PUBLIC cvrsplat::sheet
  PRIVATE nlohmann_json::nlohmann_json)
