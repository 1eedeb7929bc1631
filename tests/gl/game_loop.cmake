# samples/game_loop on the demo scene (samples/scenes/demo.json, baked by penumbra-bake scene as a
# fixture): the headless twin's path per object under an overcast and a sunny map, the GLFW window
# for 30 frames under xvfb-run (missing xvfb-run under CI=true fails), the path table of
# penumbra-scene-paths (no GL: label cli), and the three programs of the scene layer drawing the
# same pixels (same_image_test.cpp).
if(TARGET penumbra-bake AND TARGET penumbra-scene-paths)
  penumbra_add_gtest(game_loop_paths_test SOURCES ${PENUMBRA_TEST_DIR}/game_loop_paths_test.cpp
    LABELS cli)
  target_compile_definitions(game_loop_paths_test PRIVATE
    PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>"
    PENUMBRA_SCENE_PATHS="$<TARGET_FILE:penumbra-scene-paths>")
  add_dependencies(game_loop_paths_test penumbra-bake penumbra-scene-paths)
endif()

if(PENUMBRA_GL_TESTS AND TARGET penumbra-bake AND TARGET game_loop_headless
   AND TARGET game_loop_glfw)
  set(dir "${PROJECT_BINARY_DIR}/samples/game_loop/test")
  add_test(NAME sample_game_loop_bake
    COMMAND penumbra-bake scene "${PROJECT_SOURCE_DIR}/samples/scenes/demo.json" -o "${dir}" --quiet)
  set_tests_properties(sample_game_loop_bake PROPERTIES FIXTURES_SETUP game_loop_scene
                                                        LABELS "gl;cli")
  # 20 frames (past the chooser's 8-frame hysteresis): the hero's path in the last one.
  add_test(NAME sample_game_loop_headless_courtyard
    COMMAND game_loop_headless "${dir}" "${dir}/courtyard.png" --environment courtyard --frames 20
            --width 640 --height 480)
  set_tests_properties(sample_game_loop_headless_courtyard PROPERTIES
    PASS_REGULAR_EXPRESSION "\n  wuson +sh "
    FAIL_REGULAR_EXPRESSION "\n  (floor|crate|crate2) +wavelet")
  add_test(NAME sample_game_loop_headless_sunrise
    COMMAND game_loop_headless "${dir}" "${dir}/sunrise.png" --environment sunrise --frames 20
            --width 640 --height 480)
  set_tests_properties(sample_game_loop_headless_sunrise PROPERTIES
    PASS_REGULAR_EXPRESSION "\n  wuson +wavelet +[0-9]+ "
    FAIL_REGULAR_EXPRESSION "\n  (floor|crate|crate2) +wavelet")
  # A lone pack lit by an environment pack of the scene (the scene file is not needed).
  add_test(NAME sample_game_loop_headless_pack
    COMMAND game_loop_headless "${dir}/crate.shadowed.pnb" "${dir}/crate.png"
            --environment-pack "${dir}/env.studio.pnb" --frames 2)
  set_tests_properties(sample_game_loop_headless_pack PROPERTIES
    PASS_REGULAR_EXPRESSION "environment studio; 2 frames.*\n  crate +sh ")
  add_test(NAME sample_game_loop_glfw
    COMMAND "${PENUMBRA_TEST_DIR}/run_under_xvfb.sh" $<TARGET_FILE:game_loop_glfw> "${dir}"
            --environment sunrise --frames 30)
  set_tests_properties(sample_game_loop_headless_courtyard sample_game_loop_headless_sunrise
    sample_game_loop_headless_pack sample_game_loop_glfw PROPERTIES
    FIXTURES_REQUIRED game_loop_scene LABELS gl TIMEOUT 120)
  set_tests_properties(sample_game_loop_glfw PROPERTIES SKIP_RETURN_CODE 77)
endif()

if(PENUMBRA_GL_TESTS AND TARGET penumbra-bake AND TARGET penumbra-render AND TARGET penumbra-editor
   AND TARGET game_loop_headless)
  penumbra_add_gtest(gl_same_image_test SOURCES ${PENUMBRA_TEST_DIR}/same_image_test.cpp
    LIBS penumbra_stb_impl penumbra_stb LABELS gl)
  target_compile_definitions(gl_same_image_test PRIVATE
    PENUMBRA_BAKE_EXE="$<TARGET_FILE:penumbra-bake>"
    PENUMBRA_RENDER_EXE="$<TARGET_FILE:penumbra-render>"
    PENUMBRA_EDITOR_EXE="$<TARGET_FILE:penumbra-editor>"
    PENUMBRA_GAME_LOOP_EXE="$<TARGET_FILE:game_loop_headless>"
    PENUMBRA_XVFB_WRAPPER="${PENUMBRA_TEST_DIR}/run_under_xvfb.sh")
  add_dependencies(gl_same_image_test penumbra-bake penumbra-render penumbra-editor
                   game_loop_headless)
endif()
