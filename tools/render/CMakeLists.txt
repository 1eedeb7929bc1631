# penumbra-render: headless EGL renderer of imported scenes under an environment map → PNG / EXR.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
if(NOT (TARGET penumbra_gl AND TARGET penumbra_gl_headless AND TARGET penumbra_import
        AND TARGET penumbra_env AND TARGET penumbra_io AND TARGET penumbra_stb_impl))
  message(STATUS "penumbra-render: a library it needs is missing; not built")
  return()
endif()
add_executable(penumbra-render ${srcs})
target_link_libraries(penumbra-render PRIVATE penumbra_gl penumbra_gl_headless penumbra_import
                                              penumbra_env penumbra_io penumbra_stb_impl
                                              penumbra_core CLI11::CLI11)
target_compile_definitions(penumbra-render PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
