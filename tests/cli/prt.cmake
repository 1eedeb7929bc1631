# End-to-end tests of `penumbra-bake prt | info | relight` on real meshes and maps.
penumbra_add_gtest(cli_prt_test
  SOURCES ${PENUMBRA_TEST_DIR}/cli_prt_test.cpp
  LIBS nlohmann_json::nlohmann_json penumbra_stb_impl
  LABELS cli)
target_compile_definitions(cli_prt_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
add_dependencies(cli_prt_test penumbra-bake)
