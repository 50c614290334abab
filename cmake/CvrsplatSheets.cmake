# cvrsplat_add_sheets(TARGET name FILES model.cvr... OUTPUT_DIR dir [OPTIONS sheet-options...])
#
# Sprite sheets made at build time: one `cvrsplat sheet` run per input file
# (add_custom_command), its outputs declared (NAME.png and NAME.json, and the
# _indexed, _shadow and _composite layers that --indexed, --shadow and
# --composite in OPTIONS add) and a depfile written by the tool listing every
# file the run read (the model, an --anim file, a recipe's parts), so touching
# one input rebuilds only its sheet and nothing runs when nothing changed.
# TARGET is a custom target (ALL) that depends on every sheet.
function(cvrsplat_add_sheets)
  cmake_parse_arguments(S "" "TARGET;OUTPUT_DIR" "FILES;OPTIONS" ${ARGN})
  if(NOT S_TARGET OR NOT S_OUTPUT_DIR OR NOT S_FILES)
    message(FATAL_ERROR "cvrsplat_add_sheets: TARGET, OUTPUT_DIR and FILES are required")
  endif()
  if(NOT TARGET cvrsplat::cvrsplat)
    message(FATAL_ERROR "cvrsplat_add_sheets: the cvrsplat executable (cvrsplat::cvrsplat) is not available")
  endif()
  set(layers "")
  if("--indexed" IN_LIST S_OPTIONS)
    list(APPEND layers _indexed.png)
  endif()
  if("--shadow" IN_LIST S_OPTIONS OR "--composite" IN_LIST S_OPTIONS)
    list(APPEND layers _shadow.png _shadow.json)
  endif()
  if("--composite" IN_LIST S_OPTIONS)
    list(APPEND layers _composite.png _composite.json)
  endif()
  set(all_outputs "")
  file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/${S_TARGET}")
  foreach(file IN LISTS S_FILES)
    get_filename_component(abs "${file}" ABSOLUTE)
    get_filename_component(name "${file}" NAME_WE)
    set(outputs "${S_OUTPUT_DIR}/${name}.png" "${S_OUTPUT_DIR}/${name}.json")
    foreach(layer IN LISTS layers)
      list(APPEND outputs "${S_OUTPUT_DIR}/${name}${layer}")
    endforeach()
    set(depfile "${CMAKE_CURRENT_BINARY_DIR}/${S_TARGET}/${name}.d")
    add_custom_command(OUTPUT ${outputs}
      COMMAND cvrsplat::cvrsplat sheet "${abs}" -o "${S_OUTPUT_DIR}" --no-progress
              --depfile "${depfile}" ${S_OPTIONS}
      DEPENDS "${abs}" cvrsplat::cvrsplat
      DEPFILE "${depfile}"
      COMMENT "cvrsplat sheet ${name}"
      VERBATIM)
    list(APPEND all_outputs ${outputs})
  endforeach()
  add_custom_target(${S_TARGET} ALL DEPENDS ${all_outputs})
endfunction()
