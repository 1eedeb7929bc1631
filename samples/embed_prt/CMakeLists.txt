# samples/embed_prt: a game embedding the PRT runtime; a GLFW window and its headless twin share
# embed_prt.cpp. Tests (tests/gl/samples.cmake) run both on a pack baked by penumbra-bake.
if(NOT (TARGET penumbra_gl AND TARGET penumbra_runtime))
  return()
endif()
add_library(penumbra_sample_embed_prt STATIC embed_prt.cpp)
target_link_libraries(penumbra_sample_embed_prt PUBLIC penumbra_gl penumbra_runtime
                                                PRIVATE nlohmann_json::nlohmann_json)

if(TARGET penumbra_gl_headless AND TARGET penumbra_stb_impl)
  add_executable(embed_prt_headless main_headless.cpp)
  target_link_libraries(embed_prt_headless PRIVATE penumbra_sample_embed_prt penumbra_gl_headless
                                                   penumbra_stb_impl penumbra_stb)
endif()
add_executable(embed_prt_glfw main_glfw.cpp)
target_link_libraries(embed_prt_glfw PRIVATE penumbra_sample_embed_prt glfw)
