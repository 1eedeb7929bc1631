# samples/game_loop: a game loop on a baked scene through the scene layer. game_loop.h is the loop;
# main_glfw.cpp its window, main_headless.cpp the headless twin (tests/gl/game_loop.cmake).
add_executable(game_loop_glfw main_glfw.cpp)
target_link_libraries(game_loop_glfw PRIVATE Penumbra::scene glfw)
add_executable(game_loop_headless main_headless.cpp)
target_link_libraries(game_loop_headless PRIVATE Penumbra::scene Penumbra::headless stb_write)
