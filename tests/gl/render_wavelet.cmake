# penumbra-render --pack with wavelet objects against penumbra-bake relight's CPU colours.
if(PENUMBRA_GL_TESTS AND TARGET penumbra-render AND TARGET penumbra-bake AND TARGET penumbra_env)
  penumbra_add_gtest(gl_render_wavelet_test
    SOURCES ${PENUMBRA_TEST_DIR}/render_wavelet_test.cpp
    LIBS penumbra_env penumbra_runtime penumbra_core penumbra_gl_headless OpenEXR::OpenEXR
    LABELS gl cli)
  target_compile_definitions(gl_render_wavelet_test PRIVATE
    PENUMBRA_RENDER_EXE="$<TARGET_FILE:penumbra-render>"
    PENUMBRA_BAKE_EXE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(gl_render_wavelet_test penumbra-render penumbra-bake)
endif()
# 4D reflectance fields: penumbra-bake capture/import and penumbra-render (CPU and --gpu) against
# the cell-weighted sum of the basis images.
if(PENUMBRA_GL_TESTS AND TARGET penumbra-render AND TARGET penumbra-bake AND TARGET penumbra_env)
  penumbra_add_gtest(gl_render_field_test
    SOURCES ${PENUMBRA_TEST_DIR}/render_field_test.cpp
    LIBS penumbra_env penumbra_runtime penumbra_core penumbra_gl_headless
    LABELS gl cli)
  target_compile_definitions(gl_render_field_test PRIVATE
    PENUMBRA_RENDER_EXE="$<TARGET_FILE:penumbra-render>"
    PENUMBRA_BAKE_EXE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(gl_render_field_test penumbra-render penumbra-bake)
endif()
