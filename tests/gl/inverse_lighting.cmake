# Inverse lighting and ratio relighting end to end on real data, photos rendered by penumbra-render
# (headless GL): recovery against brute-force quadrature of the map, ratio relighting against the
# direct render.
if(PENUMBRA_GL_TESTS AND TARGET penumbra-render AND TARGET penumbra-bake)
  penumbra_add_gtest(gl_inverse_lighting_test
    SOURCES ${PENUMBRA_TEST_DIR}/inverse_lighting_test.cpp
    LIBS penumbra_env penumbra_gl penumbra_gl_headless penumbra_core nlohmann_json::nlohmann_json
    LABELS gl cli)
  target_compile_definitions(gl_inverse_lighting_test PRIVATE
    PENUMBRA_RENDER_EXE="$<TARGET_FILE:penumbra-render>" PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(gl_inverse_lighting_test penumbra-render penumbra-bake)
endif()
