# penumbra::runtime: lighting state and PRT objects.
penumbra_add_gtest(runtime_lighting_test
  SOURCES ${PENUMBRA_TEST_DIR}/runtime_lighting_test.cpp
  LIBS penumbra_runtime
  LABELS unit)
if(TARGET penumbra_env)
  penumbra_add_gtest(per_frame_lighting_test
    SOURCES ${PENUMBRA_TEST_DIR}/per_frame_lighting_test.cpp
    LIBS penumbra_runtime penumbra_env penumbra_core
    LABELS unit)
endif()
