# End-to-end tests of `penumbra-bake wavelet` and `relight` on wavelet packs (real mesh, real map).
if(TARGET penumbra-bake)
  penumbra_add_gtest(wavelet_cli_test
    SOURCES ${PENUMBRA_TEST_DIR}/wavelet_cli_test.cpp
    LIBS nlohmann_json::nlohmann_json OpenEXR::OpenEXR
    LABELS cli)
  target_compile_definitions(wavelet_cli_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(wavelet_cli_test penumbra-bake)
endif()
