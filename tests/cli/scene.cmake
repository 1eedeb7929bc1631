# End-to-end tests of `penumbra-bake scene`: planner report, incremental re-bakes, determinism.
if(TARGET penumbra_plan)
  penumbra_add_gtest(cli_scene_test SOURCES ${PENUMBRA_TEST_DIR}/scene_test.cpp
    LIBS nlohmann_json::nlohmann_json LABELS cli)
  target_compile_definitions(cli_scene_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_scene_test penumbra-bake)
endif()
# Receiver refinement: a box's contact shadow on a two-triangle plane, and the budget warning.
if(TARGET penumbra_plan)
  penumbra_add_gtest(cli_receiver_test SOURCES ${PENUMBRA_TEST_DIR}/receiver_test.cpp
    LIBS penumbra_runtime nlohmann_json::nlohmann_json LABELS cli)
  target_compile_definitions(cli_receiver_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_receiver_test penumbra-bake)
endif()
