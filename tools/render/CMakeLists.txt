# penumbra-render: headless EGL renderer of baked scenes, packs and imported meshes under an
# environment map → PNG / EXR, drawing through the scene layer (penumbra_scene) like a game.
if(NOT (TARGET penumbra_scene AND TARGET penumbra_gl_headless AND TARGET penumbra_import
        AND TARGET penumbra_env AND TARGET penumbra_pack_writer AND TARGET penumbra_inverse))
  message(STATUS "penumbra-render: a library it needs is missing; not built")
  return()
endif()
add_executable(penumbra-render src/main.cpp src/builtin_sphere.cpp src/ratio_render.cpp src/field_render.cpp)
target_link_libraries(penumbra-render PRIVATE penumbra_scene penumbra_gl_headless penumbra_env
                                              penumbra_import penumbra_pack_writer penumbra_core
                                              penumbra_inverse CLI11::CLI11)
target_compile_definitions(penumbra-render PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
