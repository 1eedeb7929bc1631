# penumbra::runtime: lighting state and PRT objects.
penumbra_add_gtest(runtime_lighting_test
  SOURCES ${PENUMBRA_TEST_DIR}/runtime_lighting_test.cpp
  LIBS penumbra_runtime
  LABELS unit)
