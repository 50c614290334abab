# One test executable per module. cvrsplat_test(NAME SOURCES... LIBS ...)
include(GoogleTest)
set(CVRSPLAT_SMAC_DIR "${PROJECT_SOURCE_DIR}/../shared/testdata/smac" CACHE PATH
    "Real game files for the real-data tests (skipped when absent); env CVRSPLAT_SMAC overrides")
set(CVRSPLAT_REFS_DIR "${PROJECT_SOURCE_DIR}/../shared/testdata/engine-refs" CACHE PATH
    "Engine reference images; env CVRSPLAT_REFS overrides")
set(CVRSPLAT_VOXELS_DIR "${PROJECT_SOURCE_DIR}/../shared/testdata/voxels" CACHE PATH
    "MagicaVoxel models; env CVRSPLAT_VOXELS overrides")

add_library(cvrsplat_testutil STATIC testutil.cpp)
target_link_libraries(cvrsplat_testutil PUBLIC cvrsplat_test_flags cvrsplat::units cvrsplat::import GTest::gtest)
# The tests' own code at -O1 in Release: the code under test is the libraries, built at -O3 as
# shipped; a test file compiles in two thirds of the time (test_sheet.cpp: 16.0 s at -O3, 11.2 s
# at -O1), which was most of the test command's Release and scalar builds. No -ffast-math here or
# there, so the optimisation level changes no result. The PCH (below) is built with the same flag.
set(CVRSPLAT_TEST_OPT $<$<CONFIG:Release>:-O1>)
target_compile_options(cvrsplat_testutil PRIVATE ${CVRSPLAT_TEST_OPT})
target_compile_definitions(cvrsplat_testutil PUBLIC
  CVRSPLAT_SMAC_DIR="${CVRSPLAT_SMAC_DIR}"
  CVRSPLAT_REFS_DIR="${CVRSPLAT_REFS_DIR}"
  CVRSPLAT_VOXELS_DIR="${CVRSPLAT_VOXELS_DIR}"
  CVRSPLAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CVRSPLAT_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One precompiled header for every test executable (GoogleTest and nlohmann-json are most of a
# test file's compile time): built once here, taken by cvrsplat_test() with REUSE_FROM (same flags).
target_precompile_headers(cvrsplat_testutil PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <filesystem> <string> <vector>)

# PNG reads checked against OpenImageIO (tests/png_check.h), for every test that reads a PNG.
add_library(cvrsplat_png_check STATIC png_check.cpp)
target_link_libraries(cvrsplat_png_check PUBLIC cvrsplat_test_flags cvrsplat::io_oiio GTest::gtest)
target_compile_options(cvrsplat_png_check PRIVATE ${CVRSPLAT_TEST_OPT})

# LABELS (optional) labels every discovered test, e.g. "batch" (.ci/test runs those under TSan).
function(cvrsplat_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${CVRSPLAT_TEST_OPT})
  target_link_libraries(${name} PRIVATE cvrsplat_testutil ${T_LIBS} GTest::gtest_main)
  target_precompile_headers(${name} REUSE_FROM cvrsplat_testutil)
  if(T_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS "${T_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

cvrsplat_test(test_core SOURCES test_arena.cpp test_shared_table.cpp test_cvr_read.cpp test_result.cpp test_real_decode.cpp test_walk_simd.cpp LIBS hwy::hwy)
cvrsplat_test(test_robust SOURCES test_robust.cpp alloc_counter.cpp)
# GCC 12 falsely warns that inlined library code frees interior pointers through
# the test's replacement operator delete.
target_compile_options(test_robust PRIVATE -Wno-free-nonheap-object)
# Hostile inputs built in code: allocation-counted, and the CLI runs.
cvrsplat_test(test_hostile SOURCES test_hostile_inputs.cpp alloc_counter.cpp LIBS cvrsplat::units)
target_compile_options(test_hostile PRIVATE -Wno-free-nonheap-object)
target_compile_definitions(test_hostile PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_hostile cvrsplat)
cvrsplat_test(test_image SOURCES test_image.cpp test_image_diff.cpp test_image_refs.cpp test_png_palette.cpp
  LIBS cvrsplat_png_check cvrsplat::units PNG::PNG nlohmann_json::nlohmann_json)
target_compile_definitions(test_image PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_image cvrsplat)  # the CLI smoke tests run the built binary
cvrsplat_test(test_render SOURCES test_render.cpp test_render_refs.cpp test_render_simd.cpp test_extent_bound.cpp test_prepare_cache.cpp LIBS cvrsplat_png_check cvrsplat::units nlohmann_json::nlohmann_json)
# Writer: the synthetic golden inputs, their generator, the writer/import tests.
add_library(cvrsplat_golden_inputs STATIC golden_inputs.cpp)
target_link_libraries(cvrsplat_golden_inputs PUBLIC cvrsplat_test_flags cvrsplat::import)
target_compile_options(cvrsplat_golden_inputs PRIVATE ${CVRSPLAT_TEST_OPT})
add_executable(make_golden_inputs make_golden_inputs.cpp)
target_link_libraries(make_golden_inputs PRIVATE cvrsplat_golden_inputs cvrsplat::io)
cvrsplat_test(test_writer SOURCES test_cvr_write.cpp test_vox_import.cpp LIBS cvrsplat_golden_inputs cvrsplat::units)
target_compile_definitions(test_writer PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_writer cvrsplat)  # the convert CLI test runs the built binary
# The normal-code search against its brute-force reference.
cvrsplat_test(test_normal_code SOURCES test_normal_code_fast.cpp)
# Game units: game-file parsers, colour tables, the vehicle builder's part lists.
cvrsplat_test(test_units SOURCES test_game_files.cpp test_units.cpp test_unit_refs.cpp test_unit_cli.cpp
  LIBS cvrsplat_png_check cvrsplat::units nlohmann_json::nlohmann_json)
target_compile_definitions(test_units PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_units cvrsplat)  # the CLI test runs the built binary
cvrsplat_test(test_unit_batch SOURCES test_unit_batch.cpp LIBS cvrsplat::units LABELS batch)
# Sheets and batch; the batch tests also run under ThreadSanitizer (label batch).
cvrsplat_test(test_sheet SOURCES test_sheet.cpp test_sheet_compose.cpp test_gallery.cpp LIBS cvrsplat_png_check cvrsplat::units nlohmann_json::nlohmann_json)
cvrsplat_test(test_batch SOURCES test_batch.cpp LIBS cvrsplat::units nlohmann_json::nlohmann_json
  LABELS batch)
target_compile_definitions(test_batch PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_batch cvrsplat)  # the interrupt test runs the built binary
# Golden images (docs/golden.md); CVRSPLAT_UPDATE_GOLDEN=1 rewrites them.
cvrsplat_test(test_golden SOURCES test_golden.cpp golden_suite.cpp LIBS cvrsplat_png_check cvrsplat::units
  nlohmann_json::nlohmann_json)
# Full disk, kill -9 during sheets, planted symlinks against the built CLI.
cvrsplat_test(test_io_safety SOURCES test_io_safety.cpp LIBS cvrsplat_png_check cvrsplat::units
  nlohmann_json::nlohmann_json)
target_compile_definitions(test_io_safety PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_io_safety cvrsplat)
# .cvr -> .vox export and the lossless way back; vox_check.py reads the written .vox
# with a second, independent parser.
cvrsplat_test(test_vox_export SOURCES test_vox_export.cpp LIBS cvrsplat::render cvrsplat::import)
target_compile_definitions(test_vox_export PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_vox_export cvrsplat)  # the CLI tests run the built binary
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME vox_check.golden COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/vox_check.py
  --exe $<TARGET_FILE:cvrsplat> --out ${PROJECT_BINARY_DIR}/vox_check/golden
  ${PROJECT_SOURCE_DIR}/golden/inputs ${PROJECT_SOURCE_DIR}/golden/inputs/mmmm ${PROJECT_SOURCE_DIR}/golden/inputs/floooh
  ${PROJECT_SOURCE_DIR}/golden/openhv)
add_test(NAME vox_check.real COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/vox_check.py
  --exe $<TARGET_FILE:cvrsplat> --out ${PROJECT_BINARY_DIR}/vox_check/real ${CVRSPLAT_SMAC_DIR})
# ~2 s of CPU per real file (the export and the check); the timeout allows a busy machine.
# Label "independent": the Python reader is the same in every build, so the sanitizer stages skip it
# (test_vox_export runs the exporter itself under ASan).
set_tests_properties(vox_check.golden vox_check.real PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800 LABELS independent)
# Limits and input safety of the whole tool (4, 12-14): in-process
# allocation counts for the library limits, the built CLI for the commands.
cvrsplat_test(test_limits SOURCES test_limits.cpp alloc_counter.cpp
  LIBS cvrsplat::sheet cvrsplat_golden_inputs nlohmann_json::nlohmann_json)
target_compile_options(test_limits PRIVATE -Wno-free-nonheap-object -Wno-mismatched-new-delete)  # as test_robust
target_compile_definitions(test_limits PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_limits cvrsplat)  # the CLI tests run the built binary
# The CLI's common behaviour: help, --version, info --json, errors, sheet -r.
cvrsplat_test(test_cli SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_cli cvrsplat)
# `-` as stdin, `-o -` as stdout, --quiet: the binary run with pipes; the stdin cap by allocation count.
cvrsplat_test(test_stdio SOURCES test_stdio.cpp alloc_counter.cpp)
target_compile_options(test_stdio PRIVATE -Wno-free-nonheap-object -Wno-mismatched-new-delete)  # as test_robust
target_compile_definitions(test_stdio PRIVATE CVRSPLAT_EXE="$<TARGET_FILE:cvrsplat>")
add_dependencies(test_stdio cvrsplat)
# Browser tests: the gallery and Phaser's Aseprite loader in headless Chromium,
# driven by node over the DevTools pipe (tests/browser/). They skip (77) with a message when
# chromium or Phaser is missing, unless CI is set (.ci/setup installs both).
find_program(CVRSPLAT_NODE node)
if(CVRSPLAT_NODE)
  add_test(NAME browser.gallery COMMAND ${CVRSPLAT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/gallery_test.mjs
    --exe $<TARGET_FILE:cvrsplat> --golden ${PROJECT_SOURCE_DIR}/golden/expected --smac ${CVRSPLAT_SMAC_DIR}
    --work ${CMAKE_CURRENT_BINARY_DIR}/browser_gallery)
  add_test(NAME browser.phaser_aseprite COMMAND ${CVRSPLAT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/phaser_test.mjs
    --exe $<TARGET_FILE:cvrsplat> --model ${PROJECT_SOURCE_DIR}/golden/inputs/turret.cvr
    --work ${CMAKE_CURRENT_BINARY_DIR}/browser_phaser)
  # RUN_SERIAL: two Chromiums at once on a 2-core CI machine only slow each other down.
  set_tests_properties(browser.gallery browser.phaser_aseprite PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    RUN_SERIAL ON LABELS browser)
else()
  message(WARNING "node not found: the browser tests (tests/browser) are not registered")
endif()
