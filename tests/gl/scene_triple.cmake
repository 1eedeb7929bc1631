# The scene layer's triple product path (DrawnPath::kTriple) against the public TripleRelighter.
if(PENUMBRA_GL_TESTS AND TARGET penumbra_scene AND TARGET penumbra_gl_headless
   AND TARGET penumbra_pack_writer AND TARGET penumbra_wavelet_bake)
  penumbra_add_gtest(gl_scene_triple_test SOURCES ${PENUMBRA_TEST_DIR}/scene_triple_test.cpp
    LIBS penumbra_scene penumbra_gl_headless penumbra_pack_writer penumbra_wavelet_bake
         penumbra_runtime penumbra_core LABELS gl)
endif()
