# Reproducible bakes: packs byte-identical at --threads 1, 2 and 8; irradiance JSON identical
# between runs (timings aside).
penumbra_add_gtest(cli_determinism_test SOURCES ${PENUMBRA_TEST_DIR}/determinism_test.cpp
  LIBS nlohmann_json::nlohmann_json LABELS cli)
target_compile_definitions(cli_determinism_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
add_dependencies(cli_determinism_test penumbra-bake)
