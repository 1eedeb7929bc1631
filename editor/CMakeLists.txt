# editor/: penumbra-editor (GLFW + Dear ImGui), drawing through the scene layer (penumbra_scene) like
# a game. Debian's libimgui.a provides the core; the GLFW and OpenGL 3 backends are compiled here
# from Debian's example sources so the OpenGL one uses libepoxy (IMGUI_IMPL_OPENGL_LOADER_CUSTOM,
# epoxy/gl.h forced in) instead of its own gl3w loader.
if(NOT (TARGET penumbra_scene AND TARGET penumbra_env AND TARGET penumbra_import
        AND TARGET penumbra_pack_writer AND TARGET penumbra_transfer AND IMGUI_LIBRARY AND IMGUI_INCLUDE_DIR
        AND EXISTS "${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp"))
  message(STATUS "penumbra-editor: Dear ImGui or a Penumbra library is missing; not built")
  return()
endif()

add_library(penumbra_imgui_backends STATIC "${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp"
                                           "${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp")
target_include_directories(penumbra_imgui_backends SYSTEM PUBLIC "${IMGUI_INCLUDE_DIR}"
                                                                 "${IMGUI_INCLUDE_DIR}/backends")
target_compile_definitions(penumbra_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(penumbra_imgui_backends PRIVATE -include epoxy/gl.h -w)
target_link_libraries(penumbra_imgui_backends PUBLIC "${IMGUI_LIBRARY}" glfw PkgConfig::EPOXY)

file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_executable(penumbra-editor ${srcs})
target_link_libraries(penumbra-editor PRIVATE penumbra_scene penumbra_imgui_backends penumbra_stb
                                              penumbra_env penumbra_import penumbra_pack_writer
                                              penumbra_transfer penumbra_io penumbra_core
                                              penumbra_inverse
                                              CLI11::CLI11 nlohmann_json::nlohmann_json
                                              Threads::Threads)
