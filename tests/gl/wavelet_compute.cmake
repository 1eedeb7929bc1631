# The GPU wavelet relight path (gl/wavelet_compute.h, an OpenGL 4.3 compute shader) against the CPU
# relighter (runtime/wavelet_relight.h) on llvmpipe: a baked teapot and synthetic transports, and
# the bad-input refusals.
if(PENUMBRA_GL_TESTS AND TARGET penumbra_gl AND TARGET penumbra_gl_headless
   AND TARGET penumbra_wavelet_bake AND TARGET penumbra_import)
  penumbra_add_gtest(gl_wavelet_compute_test
    SOURCES ${PENUMBRA_TEST_DIR}/wavelet_compute_test.cpp
    LIBS penumbra_gl penumbra_gl_headless penumbra_wavelet_bake penumbra_import penumbra_runtime
         penumbra_core LABELS gl)
endif()
