# samples/game_loop: a game loop on a baked scene (penumbra-bake scene). game_loop.h is the shared
# loop; main_glfw.cpp its window, main_headless.cpp the headless twin. Tests: tests/gl/game_loop.cmake.
if(NOT (TARGET penumbra_gl AND TARGET penumbra_runtime AND TARGET penumbra_env))
  return()
endif()
add_executable(game_loop_glfw main_glfw.cpp)
target_link_libraries(game_loop_glfw PRIVATE penumbra_gl penumbra_runtime penumbra_env glfw)
if(TARGET penumbra_gl_headless AND TARGET penumbra_stb_impl)
  add_executable(game_loop_headless main_headless.cpp)
  target_link_libraries(game_loop_headless PRIVATE penumbra_gl penumbra_runtime penumbra_env
                                                   penumbra_gl_headless penumbra_stb_impl penumbra_stb)
endif()
