# cvrsplat_library(NAME SOURCES... [PUBLIC deps...] [PRIVATE deps...])
# One library per subsystem folder: target cvrsplat_NAME, alias and exported
# name cvrsplat::NAME. Its public headers are included as "core/model.h" or
# <cvrsplat/core/model.h>, both in the build tree (include/cvrsplat in the
# binary dir links to the source root) and once installed (under
# include/cvrsplat); C++20 is a usage requirement; warning and sanitizer flags
# stay private to this project (cvrsplat_flags is never exported).
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/include/cvrsplat SYMBOLIC)
function(cvrsplat_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(cvrsplat_${name} ${L_SOURCES})
  add_library(cvrsplat::${name} ALIAS cvrsplat_${name})
  set_target_properties(cvrsplat_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(cvrsplat_${name} PUBLIC cxx_std_20)
  target_include_directories(cvrsplat_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cvrsplat> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(cvrsplat_${name} PUBLIC ${L_PUBLIC} PRIVATE $<BUILD_INTERFACE:cvrsplat_flags> ${L_PRIVATE})
  set_property(GLOBAL APPEND PROPERTY CVRSPLAT_LIBRARIES cvrsplat_${name})
endfunction()
