# `penumbra-bake scene` with the glossy effect: the teapot's shadowed unit pack carries its glossy
# transfer whole (clusters 0) and as clustered PCA, the report's ratio and error against the packs,
# and the effect's validation errors (exit 3 with the JSON pointer).
if(TARGET penumbra_plan)
  penumbra_add_gtest(cli_scene_glossy_test SOURCES ${PENUMBRA_TEST_DIR}/scene_glossy_test.cpp
    LIBS penumbra_runtime nlohmann_json::nlohmann_json LABELS cli)
  target_compile_definitions(cli_scene_glossy_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_scene_glossy_test penumbra-bake)
endif()
