# bake/plan: scene file parser, convexity/separation rules, content hash.
if(TARGET penumbra_plan)
  penumbra_add_gtest(plan_test SOURCES ${PENUMBRA_TEST_DIR}/plan_test.cpp
    LIBS penumbra_plan penumbra_import penumbra_transfer penumbra_core LABELS unit)
endif()
# bake/plan: the shard plan of a sharded scene bake (scene_shard.h).
if(TARGET penumbra_plan)
  penumbra_add_gtest(shard_plan_test SOURCES ${PENUMBRA_TEST_DIR}/shard_plan_test.cpp
    LIBS penumbra_plan penumbra_import penumbra_transfer penumbra_core LABELS unit)
endif()
