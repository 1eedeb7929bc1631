# End-to-end tests of `penumbra-bake irradiance` on every real map and on bad inputs.
penumbra_add_gtest(cli_irradiance_test
  SOURCES ${PENUMBRA_TEST_DIR}/cli_irradiance_test.cpp
  LIBS nlohmann_json::nlohmann_json OpenEXR::OpenEXR
  LABELS cli)
target_compile_definitions(cli_irradiance_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
add_dependencies(cli_irradiance_test penumbra-bake)
