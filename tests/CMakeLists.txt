# tests/: unit (pure CPU), numeric (hard cases with stated tolerances), gl (needs an EGL context,
# label "gl"), cli (end to end through the programs, label "cli"), fuzz (libFuzzer targets), bench
# (Google Benchmark; never run as tests). Each directory includes its *.cmake fragments, one per
# area, so each area registers its own tests.
include(GoogleTest)

# penumbra_add_gtest(NAME SOURCES a.cpp... LIBS lib... [LABELS l...])
function(penumbra_add_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}"
    PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PENUMBRA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

foreach(part unit numeric gl cli fuzz bench)
  file(GLOB fragments CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cmake")
  foreach(f IN LISTS fragments)
    set(PENUMBRA_TEST_DIR "${CMAKE_CURRENT_SOURCE_DIR}/${part}")
    include("${f}")
  endforeach()
endforeach()
