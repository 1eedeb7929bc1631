# Haar and sparse transport at the edges: N = 1 and N = 256/1024 faces, columns spanning 12 decades.
penumbra_add_gtest(haar_numeric_test
  SOURCES ${PENUMBRA_TEST_DIR}/haar_numeric_test.cpp
  LIBS penumbra_runtime penumbra_core
  LABELS numeric)
