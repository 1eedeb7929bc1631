# runtime/: what a game links. core (CPU math, GLM only) is shared with bake/; gl is the only code
# that sees OpenGL. Sources are globbed per library so each file has one job and no list to edit.
function(penumbra_glob_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${dir}/*.cpp")
  if(NOT srcs)
    return()
  endif()
  add_library(${name} STATIC ${srcs})
  add_library(penumbra::${dir} ALIAS ${name})
  target_include_directories(${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                     PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
endfunction()

penumbra_glob_library(penumbra_core core)
if(TARGET penumbra_core)
  target_link_libraries(penumbra_core PUBLIC glm::glm Threads::Threads)
endif()

penumbra_glob_library(penumbra_runtime runtime)
if(TARGET penumbra_runtime)
  target_link_libraries(penumbra_runtime PUBLIC penumbra_core PRIVATE nlohmann_json::nlohmann_json)
endif()

penumbra_glob_library(penumbra_gl gl)
if(TARGET penumbra_gl)
  target_link_libraries(penumbra_gl PUBLIC penumbra_core PkgConfig::EPOXY)
  if(TARGET penumbra_runtime)
    target_link_libraries(penumbra_gl PUBLIC penumbra_runtime)
  endif()
  file(GLOB shaders CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/gl/shaders/*.vert"
                                      "${CMAKE_CURRENT_SOURCE_DIR}/src/gl/shaders/*.frag")
  penumbra_embed_shaders(penumbra_gl "penumbra::gl::shaders" ${shaders})
endif()

# The scene layer a game embeds (penumbra/scene/scene.h): baked scenes drawn through gl.
penumbra_glob_library(penumbra_scene scene)
if(TARGET penumbra_scene)
  target_link_libraries(penumbra_scene PUBLIC penumbra_gl penumbra_runtime penumbra_core)
endif()

# Headless EGL context (surfaceless Mesa here, any GPU driver elsewhere): tools and tests only.
penumbra_glob_library(penumbra_gl_headless gl_headless)
if(TARGET penumbra_gl_headless)
  target_link_libraries(penumbra_gl_headless PUBLIC PkgConfig::EPOXY PkgConfig::EGL)
endif()
