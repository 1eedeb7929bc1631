# Sharded scene bakes: `scene --shard I/N` + `merge` byte-identical to a one-process bake for
# N = 1, 2, 4, 7; missing shards named by the merge; option checks.
if(TARGET penumbra_plan)
  penumbra_add_gtest(cli_shard_test SOURCES ${PENUMBRA_TEST_DIR}/shard_test.cpp
    LIBS nlohmann_json::nlohmann_json LABELS cli)
  target_compile_definitions(cli_shard_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_shard_test penumbra-bake)
endif()
