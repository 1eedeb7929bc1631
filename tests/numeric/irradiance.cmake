# The 9-coefficient irradiance against brute-force per-normal integration over every real map.
penumbra_add_gtest(irradiance_accuracy_test
  SOURCES ${PENUMBRA_TEST_DIR}/irradiance_accuracy_test.cpp
  LIBS penumbra_env penumbra_core
  LABELS numeric)
