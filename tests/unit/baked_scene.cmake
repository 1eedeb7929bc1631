# runtime::BakedScene: opens a scene baked by `penumbra-bake scene` in the test (tests/unit/baked_scene_test.cpp).
if(TARGET penumbra-bake)
  penumbra_add_gtest(baked_scene_test SOURCES ${PENUMBRA_TEST_DIR}/baked_scene_test.cpp
    LIBS penumbra_runtime penumbra_env penumbra_pack_writer nlohmann_json::nlohmann_json
    LABELS unit)
  target_compile_definitions(baked_scene_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(baked_scene_test penumbra-bake)
endif()
