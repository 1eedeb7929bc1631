# penumbra-editor end to end under xvfb-run (a real GLFW window): a --script rotates the
# environment and takes screenshots, compared with penumbra-render's images of the same settings.
# Missing xvfb-run fails under CI=true (run_under_xvfb.sh), else the window tests are skipped.
if(PENUMBRA_GL_TESTS AND TARGET penumbra-editor AND TARGET penumbra-render AND TARGET penumbra-bake)
  penumbra_add_gtest(gl_editor_test
    SOURCES ${PENUMBRA_TEST_DIR}/editor_test.cpp
    LIBS penumbra_stb_impl penumbra_stb LABELS gl)
  target_compile_definitions(gl_editor_test PRIVATE
    PENUMBRA_EDITOR_EXE="$<TARGET_FILE:penumbra-editor>"
    PENUMBRA_RENDER_EXE="$<TARGET_FILE:penumbra-render>"
    PENUMBRA_BAKE_EXE="$<TARGET_FILE:penumbra-bake>"
    PENUMBRA_XVFB_WRAPPER="${PENUMBRA_TEST_DIR}/run_under_xvfb.sh")
  add_dependencies(gl_editor_test penumbra-editor penumbra-render penumbra-bake)
endif()

# The artist's editor: layout, per-object numbers against the ray-traced reference, warnings and
# lighting setups saved in the scene file, each one scripted session under xvfb-run.
if(PENUMBRA_GL_TESTS AND TARGET penumbra-editor AND TARGET penumbra-bake AND TARGET penumbra_env)
  penumbra_add_gtest(gl_editor_artist_test
    SOURCES ${PENUMBRA_TEST_DIR}/editor_artist_test.cpp
    LIBS penumbra_env penumbra_stb_impl penumbra_stb nlohmann_json::nlohmann_json LABELS gl)
  target_compile_definitions(gl_editor_artist_test PRIVATE
    PENUMBRA_EDITOR_EXE="$<TARGET_FILE:penumbra-editor>"
    PENUMBRA_BAKE_EXE="$<TARGET_FILE:penumbra-bake>"
    PENUMBRA_XVFB_WRAPPER="${PENUMBRA_TEST_DIR}/run_under_xvfb.sh")
  add_dependencies(gl_editor_artist_test penumbra-editor penumbra-bake)
endif()
