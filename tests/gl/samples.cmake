# samples/embed_prt end to end: penumbra-bake bakes a small pack (teapot, order 4) and a lighting
# JSON (royal_esplanade, order 4) as a fixture; the headless twin writes a PNG, the GLFW window
# draws 30 frames under xvfb-run. Missing data or a missing xvfb-run under CI=true fail.
if(PENUMBRA_GL_TESTS AND TARGET penumbra-bake AND TARGET embed_prt_headless
   AND TARGET embed_prt_glfw)
  set(dir "${PROJECT_BINARY_DIR}/samples/embed_prt/test")
  file(MAKE_DIRECTORY "${dir}")
  add_test(NAME sample_embed_prt_bake
    COMMAND penumbra-bake prt "${PENUMBRA_DATA_DIR}/meshes/teapot.obj" --order 4 --rays 64
            --quiet -o "${dir}/teapot.pnb")
  add_test(NAME sample_embed_prt_lighting
    COMMAND penumbra-bake irradiance "${PENUMBRA_DATA_DIR}/envmaps/royal_esplanade_1k.hdr"
            --order 4 -o "${dir}/lighting.json")
  set_tests_properties(sample_embed_prt_bake sample_embed_prt_lighting PROPERTIES
    FIXTURES_SETUP embed_prt_inputs LABELS "gl;cli")
  add_test(NAME sample_embed_prt_headless
    COMMAND embed_prt_headless "${dir}/teapot.pnb" "${dir}/lighting.json" "${dir}/frame.png"
            --time 1.5)
  add_test(NAME sample_embed_prt_glfw
    COMMAND "${PENUMBRA_TEST_DIR}/run_under_xvfb.sh" $<TARGET_FILE:embed_prt_glfw>
            "${dir}/teapot.pnb" "${dir}/lighting.json" --frames 30)
  set_tests_properties(sample_embed_prt_headless sample_embed_prt_glfw PROPERTIES
    FIXTURES_REQUIRED embed_prt_inputs LABELS gl TIMEOUT 120)
  set_tests_properties(sample_embed_prt_glfw PROPERTIES SKIP_RETURN_CODE 77)
endif()
