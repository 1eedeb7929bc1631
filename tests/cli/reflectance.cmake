# `penumbra-bake reflectance-field capture|import` end to end (files, manifest, pack, relit EXR).
if(TARGET penumbra-bake AND TARGET penumbra_env)
  penumbra_add_gtest(cli_reflectance_test SOURCES ${PENUMBRA_TEST_DIR}/reflectance_cli_test.cpp
    LIBS penumbra_env penumbra_runtime penumbra_core nlohmann_json::nlohmann_json LABELS cli)
  target_compile_definitions(cli_reflectance_test PRIVATE
    PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_reflectance_test penumbra-bake)
endif()
