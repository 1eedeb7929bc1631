# bake/wavelet: the triple product visibility bake (Ng, Ramamoorthi & Hanrahan 2004).
if(TARGET penumbra_wavelet_bake)
  penumbra_add_gtest(triple_bake_test SOURCES ${PENUMBRA_TEST_DIR}/triple_bake_test.cpp
    LIBS penumbra_wavelet_bake penumbra_runtime penumbra_core LABELS unit)
endif()
