# penumbra-render: headless EGL renderer of imported scenes under an environment map → PNG / EXR.
# penumbra_render_scene holds what penumbra-render and penumbra-editor share (cameras, GPU scenes,
# frame rendering, image output) so both draw the same picture from the same settings.
if(NOT (TARGET penumbra_gl AND TARGET penumbra_gl_headless AND TARGET penumbra_import
        AND TARGET penumbra_env AND TARGET penumbra_io AND TARGET penumbra_stb_impl))
  message(STATUS "penumbra-render: a library it needs is missing; not built")
  return()
endif()
set(dir "${CMAKE_CURRENT_SOURCE_DIR}/src")
add_library(penumbra_render_scene STATIC "${dir}/render_scene.cpp"
                                         "${dir}/prt_render_scene.cpp" "${dir}/image_output.cpp"
                                         "${dir}/wavelet_lighting.cpp"
                                         "${dir}/wavelet_render_scene.cpp")
target_include_directories(penumbra_render_scene PUBLIC "${dir}")
target_link_libraries(penumbra_render_scene PUBLIC penumbra_scene penumbra_gl penumbra_runtime penumbra_import penumbra_core
                                            PRIVATE penumbra_io penumbra_env penumbra_stb_impl penumbra_stb)

add_executable(penumbra-render "${dir}/main.cpp")
target_link_libraries(penumbra-render PRIVATE penumbra_render_scene penumbra_gl_headless
                                              penumbra_env penumbra_core CLI11::CLI11)
target_compile_definitions(penumbra-render PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
