# Bad input through every command (penumbra-bake irradiance/prt/info/relight, penumbra-render):
# each case asserts the exit-code class (1 usage, 2 I/O, 3 invalid input, 4 internal) and part of
# the one-line message. penumbra-render cases all fail before a GL context is made.
penumbra_add_gtest(cli_bad_input_test SOURCES ${PENUMBRA_TEST_DIR}/bad_input_test.cpp
  LIBS OpenEXR::OpenEXR LABELS cli)
target_compile_definitions(cli_bad_input_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
add_dependencies(cli_bad_input_test penumbra-bake)
if(TARGET penumbra-render)
  target_compile_definitions(cli_bad_input_test PRIVATE
    PENUMBRA_RENDER="$<TARGET_FILE:penumbra-render>")
  add_dependencies(cli_bad_input_test penumbra-render)
endif()
