# Triple product wavelet integrals (Ng, Ramamoorthi & Hanrahan 2004): tripling coefficients, the
# linear-time Haar product, row-major sparse signals, BRDF tables and the glossy relighter.
penumbra_add_gtest(haar_triple_test
  SOURCES ${PENUMBRA_TEST_DIR}/haar_triple_test.cpp
  LIBS penumbra_core
  LABELS unit)
