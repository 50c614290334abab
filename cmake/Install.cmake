# The installed package: every subsystem library as cvrsplat::NAME, public
# headers under include/cvrsplat/<folder>/ (render/detail/ stays private),
# cvrsplatConfig.cmake with its version file and find_dependency calls, and
# cvrsplat_add_sheets() (cmake/CvrsplatSheets.cmake) for build-time sheets.
include(CMakePackageConfigHelpers)
get_property(_libs GLOBAL PROPERTY CVRSPLAT_LIBRARIES)
if(TARGET cvrsplat)
  list(APPEND _libs cvrsplat)  # exported as cvrsplat::cvrsplat for cvrsplat_add_sheets()
endif()
if(TARGET cvrsplat-diff)
  install(TARGETS cvrsplat-diff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # `cvrsplat diff` of non-PNG files
endif()
install(TARGETS ${_libs} EXPORT cvrsplatTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(_dir core import render io sheet units)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cvrsplat/${_dir}
    FILES_MATCHING PATTERN "*.h" PATTERN "detail" EXCLUDE)
endforeach()
set(_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/cvrsplat)
install(EXPORT cvrsplatTargets NAMESPACE cvrsplat:: DESTINATION ${_cmakedir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cvrsplatConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cvrsplatConfig.cmake INSTALL_DESTINATION ${_cmakedir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cvrsplatConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cvrsplatConfig.cmake ${PROJECT_BINARY_DIR}/cvrsplatConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/CvrsplatSheets.cmake ${PROJECT_SOURCE_DIR}/cmake/FindLibdeflate.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindNettle.cmake ${PROJECT_SOURCE_DIR}/cmake/PkgConfigLibrary.cmake
  DESTINATION ${_cmakedir})
