# tests/: unit (pure CPU), numeric (hard cases with stated tolerances), gl (needs an EGL context,
# label "gl"), cli (end to end through the programs, label "cli"), fuzz (libFuzzer targets), bench
# (Google Benchmark; never run as tests). Each directory includes its *.cmake fragments, one per
# area, so each area registers its own tests.
include(GoogleTest)

set(PENUMBRA_TEST_DEFINITIONS
  PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}"
  PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PENUMBRA_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One precompiled header shared by every gtest target: GoogleTest, nlohmann-json and the standard
# headers most tests use. Parsing them was about a third of a test's compile time, twice over in
# CI (Release and ASan; docs/RELIABILITY.md, "CI time"). The targets reuse it, so they must keep
# its compile options: the same definitions above, nothing that changes code generation.
# An executable (never run), so that it is compiled with the tests' -fPIE, not a library's -fPIC.
add_executable(penumbra_test_pch "${CMAKE_CURRENT_SOURCE_DIR}/support/test_pch.cpp")
target_link_libraries(penumbra_test_pch PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(penumbra_test_pch PRIVATE ${PENUMBRA_TEST_DEFINITIONS})
target_precompile_headers(penumbra_test_pch PRIVATE
  <gtest/gtest.h> <nlohmann/json.hpp>
  <algorithm> <array> <cmath> <cstdint> <cstdio> <cstring> <filesystem> <fstream> <functional>
  <limits> <map> <memory> <random> <set> <sstream> <string> <vector>)

# penumbra_add_gtest(NAME SOURCES a.cpp... LIBS lib... [LABELS l...] [PROPERTIES p v...])
# PROPERTIES: more ctest properties for every discovered case (fixtures, environment).
function(penumbra_add_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${PENUMBRA_TEST_DEFINITIONS})
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  target_precompile_headers(${name} REUSE_FROM penumbra_test_pch)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}" ${T_PROPERTIES})
endfunction()

foreach(part unit numeric gl cli fuzz bench)
  file(GLOB fragments CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cmake")
  foreach(f IN LISTS fragments)
    set(PENUMBRA_TEST_DIR "${CMAKE_CURRENT_SOURCE_DIR}/${part}")
    include("${f}")
  endforeach()
endforeach()
