# Bad input through every command (penumbra-bake irradiance/prt/info/relight, penumbra-render):
# each case asserts the exit-code class (1 usage, 2 I/O, 3 invalid input, 4 internal) and part of
# the one-line message. penumbra-render cases all fail before a GL context is made.
# The fixtures (bad_input_test.cpp) are made once per ctest run by cli_bad_input_fixtures and
# read by every case; cli_bad_input_fixtures_cleanup removes them.
set(bad_input_dir "${CMAKE_CURRENT_BINARY_DIR}/bad_input_fixtures")
penumbra_add_gtest(cli_bad_input_test SOURCES ${PENUMBRA_TEST_DIR}/bad_input_test.cpp
  LIBS OpenEXR::OpenEXR LABELS cli
  PROPERTIES ENVIRONMENT "PENUMBRA_BAD_INPUT_DIR=${bad_input_dir}" FIXTURES_REQUIRED bad_input)
add_test(NAME cli_bad_input_fixtures
         COMMAND cli_bad_input_test --gtest_filter=Cli/BadInput.ExitCodeAndOneLineMessage/no_subcommand)
set_tests_properties(cli_bad_input_fixtures PROPERTIES LABELS cli FIXTURES_SETUP bad_input
  ENVIRONMENT "PENUMBRA_BAD_INPUT_DIR=${bad_input_dir};PENUMBRA_BAD_INPUT_MAKE=1")
add_test(NAME cli_bad_input_fixtures_cleanup
         COMMAND ${CMAKE_COMMAND} -E rm -rf "${bad_input_dir}")
set_tests_properties(cli_bad_input_fixtures_cleanup PROPERTIES LABELS cli FIXTURES_CLEANUP bad_input)
target_compile_definitions(cli_bad_input_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
add_dependencies(cli_bad_input_test penumbra-bake)
if(TARGET penumbra-render)
  target_compile_definitions(cli_bad_input_test PRIVATE
    PENUMBRA_RENDER="$<TARGET_FILE:penumbra-render>")
  add_dependencies(cli_bad_input_test penumbra-render)
endif()
