# Haar wavelets on cube faces, quantization, light-major sparse transport, term selection and the
# per-frame product (Ng, Ramamoorthi & Hanrahan 2003).
penumbra_add_gtest(haar_transform_test
  SOURCES ${PENUMBRA_TEST_DIR}/haar_transform_test.cpp
  LIBS penumbra_core
  LABELS unit)
penumbra_add_gtest(wavelet_quantize_test
  SOURCES ${PENUMBRA_TEST_DIR}/wavelet_quantize_test.cpp
  LIBS penumbra_core
  LABELS unit)
penumbra_add_gtest(wavelet_select_test
  SOURCES ${PENUMBRA_TEST_DIR}/wavelet_select_test.cpp
  LIBS penumbra_core
  LABELS unit)
penumbra_add_gtest(wavelet_product_test
  SOURCES ${PENUMBRA_TEST_DIR}/wavelet_product_test.cpp
  LIBS penumbra_runtime penumbra_core
  LABELS unit)
if(TARGET penumbra_env)
  penumbra_add_gtest(wavelet_envmap_test
    SOURCES ${PENUMBRA_TEST_DIR}/wavelet_envmap_test.cpp
    LIBS penumbra_runtime penumbra_env penumbra_core
    LABELS unit)
endif()
