# samples/game_loop and samples/scene_paths on the demo scene (samples/scenes/demo.json, baked by
# penumbra-bake scene as a fixture): the headless twin's path per object under an overcast and a sunny
# map, the GLFW window for 30 frames under xvfb-run (missing xvfb-run under CI=true fails), and the
# path table of penumbra-scene-paths (no GL: label cli).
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
    COMMAND game_loop_headless "${dir}" "${dir}/courtyard.png" --env courtyard --frames 20)
  set_tests_properties(sample_game_loop_headless_courtyard PROPERTIES
    PASS_REGULAR_EXPRESSION "\n  wuson +sh +sh order"
    FAIL_REGULAR_EXPRESSION "\n  (floor|crate|crate2) +wavelet")
  add_test(NAME sample_game_loop_headless_sunrise
    COMMAND game_loop_headless "${dir}" "${dir}/sunrise.png" --env sunrise --frames 20)
  set_tests_properties(sample_game_loop_headless_sunrise PROPERTIES
    PASS_REGULAR_EXPRESSION "\n  wuson +wavelet +wavelet [0-9]+ terms"
    FAIL_REGULAR_EXPRESSION "\n  (floor|crate|crate2) +wavelet")
  add_test(NAME sample_game_loop_glfw
    COMMAND "${PENUMBRA_TEST_DIR}/run_under_xvfb.sh" $<TARGET_FILE:game_loop_glfw> "${dir}" sunrise
            --frames 30)
  set_tests_properties(sample_game_loop_headless_courtyard sample_game_loop_headless_sunrise
    sample_game_loop_glfw PROPERTIES FIXTURES_REQUIRED game_loop_scene LABELS gl TIMEOUT 120)
  set_tests_properties(sample_game_loop_glfw PROPERTIES SKIP_RETURN_CODE 77)
endif()
