# Triple product wavelet integrals (Ng, Ramamoorthi & Hanrahan 2004): tripling coefficients, the
# linear-time Haar product, row-major sparse signals, BRDF tables and the glossy relighter.
penumbra_add_gtest(haar_triple_test
  SOURCES ${PENUMBRA_TEST_DIR}/haar_triple_test.cpp
  LIBS penumbra_core
  LABELS unit)
penumbra_add_gtest(triple_relight_test
  SOURCES ${PENUMBRA_TEST_DIR}/triple_relight_test.cpp
  LIBS penumbra_runtime penumbra_core
  LABELS unit)
penumbra_add_gtest(brdf_table_test
  SOURCES ${PENUMBRA_TEST_DIR}/brdf_table_test.cpp
  LIBS penumbra_core
  LABELS unit)
