# editor/: penumbra-editor (GLFW + Dear ImGui).
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
if(srcs)
  add_executable(penumbra-editor ${srcs})
endif()
