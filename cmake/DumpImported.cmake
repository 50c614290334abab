# With -DCVRSPLAT_DUMP_IMPORTED=FILE, writes one line per file or folder that
# an imported target of the root directory's find_package calls references
# ("TARGET PROPERTY PATH"), and each package config file ("CONFIG VAR PATH").
# .ci/check-setup reads it to check that .ci/setup installs every one.
function(cvrsplat_dump_imported file)
  get_property(targets DIRECTORY "${PROJECT_SOURCE_DIR}" PROPERTY IMPORTED_TARGETS)
  set(out "")
  set(props IMPORTED_LOCATION IMPORTED_LOCATION_RELEASE IMPORTED_LOCATION_RELWITHDEBINFO
      IMPORTED_LOCATION_DEBUG IMPORTED_LOCATION_NOCONFIG IMPORTED_LOCATION_NONE
      IMPORTED_IMPLIB IMPORTED_IMPLIB_RELEASE IMPORTED_IMPLIB_NOCONFIG
      INTERFACE_LINK_LIBRARIES INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES
      IMPORTED_LINK_INTERFACE_LIBRARIES IMPORTED_LINK_INTERFACE_LIBRARIES_RELEASE
      IMPORTED_LINK_DEPENDENT_LIBRARIES_RELEASE)
  foreach(t IN LISTS targets)
    foreach(p IN LISTS props)
      get_target_property(v ${t} ${p})
      if(NOT v)
        continue()
      endif()
      foreach(item IN LISTS v)
        # Generator expressions: keep the path inside $<...:PATH>, if any.
        string(REGEX REPLACE "^\\$<[^:]*:(.*)>$" "\\1" item "${item}")
        if(IS_ABSOLUTE "${item}")
          string(APPEND out "${t} ${p} ${item}\n")
        endif()
      endforeach()
    endforeach()
  endforeach()
  get_cmake_property(vars VARIABLES)
  foreach(var IN LISTS vars)
    if(var MATCHES "_CONFIG$" AND EXISTS "${${var}}" AND NOT IS_DIRECTORY "${${var}}")
      string(APPEND out "CONFIG ${var} ${${var}}\n")
    endif()
  endforeach()
  file(WRITE "${file}" "${out}")
endfunction()
