# End-to-end tests of `penumbra-bake wavelet --glossy` (triple product packs, format 1.6): the
# pack read back by the runtime and relit against a brute-force texel sum computed in the test.
if(TARGET penumbra-bake)
  penumbra_add_gtest(cli_wavelet_glossy_test
    SOURCES ${PENUMBRA_TEST_DIR}/wavelet_glossy_test.cpp
    LIBS penumbra_runtime penumbra_core nlohmann_json::nlohmann_json
    LABELS cli)
  target_compile_definitions(cli_wavelet_glossy_test PRIVATE
    PENUMBRA_BAKE_EXE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_wavelet_glossy_test penumbra-bake)
endif()
