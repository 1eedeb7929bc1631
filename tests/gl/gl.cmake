# GL tests: a headless EGL context (Mesa llvmpipe on CI), the same shaders a game runs, compared
# pixel by pixel with the CPU path. Registered only with PENUMBRA_GL_TESTS.
if(PENUMBRA_GL_TESTS AND TARGET penumbra_gl AND TARGET penumbra_gl_headless)
  penumbra_add_gtest(gl_irradiance_shading_test
    SOURCES ${PENUMBRA_TEST_DIR}/irradiance_shading_test.cpp
    LIBS penumbra_gl penumbra_gl_headless penumbra_core LABELS gl)
  penumbra_add_gtest(gl_program_test
    SOURCES ${PENUMBRA_TEST_DIR}/program_test.cpp
    LIBS penumbra_gl penumbra_gl_headless LABELS gl)
  penumbra_add_gtest(gl_environment_background_test
    SOURCES ${PENUMBRA_TEST_DIR}/environment_background_test.cpp
    LIBS penumbra_gl penumbra_gl_headless penumbra_core LABELS gl)
  penumbra_add_gtest(gl_tone_map_test
    SOURCES ${PENUMBRA_TEST_DIR}/tone_map_test.cpp
    LIBS penumbra_gl LABELS gl)
endif()

# penumbra-render end to end (exit codes, a pixel against the CPU pipeline).
if(PENUMBRA_GL_TESTS AND TARGET penumbra-render)
  penumbra_add_gtest(gl_render_tool_test
    SOURCES ${PENUMBRA_TEST_DIR}/render_tool_test.cpp
    LIBS penumbra_env penumbra_core penumbra_gl_headless penumbra_pack_writer OpenEXR::OpenEXR
         LABELS gl cli)
  target_compile_definitions(gl_render_tool_test PRIVATE
    PENUMBRA_RENDER_EXE="$<TARGET_FILE:penumbra-render>")
  add_dependencies(gl_render_tool_test penumbra-render)
endif()

# SH PRT and streamed vertex colours against the CPU (runtime::PrtScene::relight, quadrature).
if(PENUMBRA_GL_TESTS AND TARGET penumbra_gl AND TARGET penumbra_gl_headless
   AND TARGET penumbra_pack_writer)
  penumbra_add_gtest(gl_prt_shading_test
    SOURCES ${PENUMBRA_TEST_DIR}/prt_shading_test.cpp
    LIBS penumbra_gl penumbra_gl_headless penumbra_pack_writer penumbra_runtime penumbra_core
    LABELS gl)
endif()
if(PENUMBRA_GL_TESTS AND TARGET penumbra_gl AND TARGET penumbra_gl_headless)
  penumbra_add_gtest(gl_streamed_color_test
    SOURCES ${PENUMBRA_TEST_DIR}/streamed_color_test.cpp
    LIBS penumbra_gl penumbra_gl_headless LABELS gl)
endif()
# glTF materials drawn by penumbra-render (texture, culling, MASK, BLEND) on files the test writes.
if(PENUMBRA_GL_TESTS AND TARGET penumbra-render)
  penumbra_add_gtest(gl_material_render_test
    SOURCES ${PENUMBRA_TEST_DIR}/material_render_test.cpp
    LIBS penumbra_env penumbra_core penumbra_stb_impl penumbra_stb nlohmann_json::nlohmann_json
         OpenEXR::OpenEXR LABELS gl cli)
  target_compile_definitions(gl_material_render_test PRIVATE
    PENUMBRA_RENDER_EXE="$<TARGET_FILE:penumbra-render>")
  add_dependencies(gl_material_render_test penumbra-render)
endif()

# Material edits without a re-bake (Scene::setEditableAlbedo) against a full re-bake, drawn.
if(PENUMBRA_GL_TESTS AND TARGET penumbra_scene AND TARGET penumbra_transfer)
  penumbra_add_gtest(gl_reshade_scene_test SOURCES ${PENUMBRA_TEST_DIR}/reshade_scene_test.cpp
    LIBS penumbra_scene penumbra_gl_headless penumbra_transfer penumbra_pack_writer LABELS gl)
endif()
# Glossy PRT (whole matrices and clustered PCA) against the CPU reference.
if(PENUMBRA_GL_TESTS AND TARGET penumbra_gl AND TARGET penumbra_gl_headless AND TARGET penumbra_cpca)
  penumbra_add_gtest(gl_glossy_shading_test
    SOURCES ${PENUMBRA_TEST_DIR}/glossy_shading_test.cpp
    LIBS penumbra_gl penumbra_gl_headless penumbra_cpca penumbra_runtime penumbra_core LABELS gl)
endif()
