# A game's captured cube through the scene layer against the public routines it is made of.
if(PENUMBRA_GL_TESTS AND TARGET penumbra_scene AND TARGET penumbra_gl_headless
   AND TARGET penumbra_pack_writer AND TARGET penumbra_env)
  penumbra_add_gtest(gl_scene_capture_test SOURCES ${PENUMBRA_TEST_DIR}/scene_capture_test.cpp
    LIBS penumbra_scene penumbra_gl_headless penumbra_pack_writer penumbra_env penumbra_runtime
         penumbra_core LABELS gl)
endif()
