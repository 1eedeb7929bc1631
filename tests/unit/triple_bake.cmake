# bake/wavelet: the triple product visibility bake (Ng, Ramamoorthi & Hanrahan 2004).
if(TARGET penumbra_wavelet_bake)
  penumbra_add_gtest(triple_bake_test SOURCES ${PENUMBRA_TEST_DIR}/triple_bake_test.cpp
    LIBS penumbra_wavelet_bake penumbra_runtime penumbra_core LABELS unit)
endif()
# Format 1.6: the triple product chunks (TVIS TMAT TLOB + THFB THSC THIX THVL).
if(TARGET penumbra_wavelet_bake AND TARGET penumbra_pack_writer)
  penumbra_add_gtest(pack_triple_test SOURCES ${PENUMBRA_TEST_DIR}/pack_triple_test.cpp
    LIBS penumbra_pack_writer penumbra_wavelet_bake penumbra_runtime penumbra_core ZLIB::ZLIB
    LABELS unit)
endif()
