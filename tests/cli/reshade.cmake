# `penumbra-bake reshade` end to end (parameterized re-shading, bake/reshade_bake.h).
if(TARGET penumbra-bake)
  penumbra_add_gtest(cli_reshade_test SOURCES ${PENUMBRA_TEST_DIR}/reshade_cli_test.cpp
    LIBS penumbra_runtime nlohmann_json::nlohmann_json penumbra_stb_impl LABELS cli)
  target_include_directories(cli_reshade_test PRIVATE "${PROJECT_SOURCE_DIR}/bake/import/include")
  target_compile_definitions(cli_reshade_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_reshade_test penumbra-bake)
endif()
