# runtime/: what a game links (docs/EMBEDDING.md). core (CPU math, GLM only) is shared with bake/;
# runtime reads packs and scenes (no GL); gl is the only code that sees OpenGL; scene is the layer a
# game embeds. Sources are globbed per library so each file has one job and no list to edit. Each
# library is also Penumbra::<name> (in the tree and in the installed package).
function(penumbra_glob_library name dir export)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${dir}/*.cpp")
  add_library(${name} STATIC ${srcs})
  add_library(penumbra::${dir} ALIAS ${name})
  add_library(Penumbra::${export} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                     PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
endfunction()

penumbra_glob_library(penumbra_core core core)
target_link_libraries(penumbra_core PUBLIC glm::glm Threads::Threads)

penumbra_glob_library(penumbra_runtime runtime runtime)
target_link_libraries(penumbra_runtime PUBLIC penumbra_core)
# The wavelet and triple products' kernels give the same bytes on every instruction set only if
# the compiler never fuses a multiply and an add on its own (wavelet_kernels.h, triple_kernels.h).
set_source_files_properties(src/runtime/wavelet_kernels_sse2.cpp src/runtime/wavelet_kernels_avx2.cpp
                            src/runtime/triple_kernels_sse2.cpp src/runtime/triple_kernels_avx2.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

penumbra_glob_library(penumbra_gl gl gl)
target_link_libraries(penumbra_gl PUBLIC penumbra_core penumbra_runtime PkgConfig::EPOXY)
file(GLOB shaders CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/gl/shaders/*.vert"
                                    "${CMAKE_CURRENT_SOURCE_DIR}/src/gl/shaders/*.frag"
                                    "${CMAKE_CURRENT_SOURCE_DIR}/src/gl/shaders/*.comp"
                                    "${CMAKE_CURRENT_SOURCE_DIR}/include/penumbra/gl/*.glsl")
penumbra_embed_shaders(penumbra_gl "penumbra::gl::shaders" ${shaders})

# The scene layer a game embeds (penumbra/scene/scene.h): baked scenes drawn through gl.
penumbra_glob_library(penumbra_scene scene scene)
target_link_libraries(penumbra_scene PUBLIC penumbra_gl penumbra_runtime penumbra_core)

# Headless EGL context (surfaceless Mesa here, any GPU driver elsewhere): tools, tests, samples.
penumbra_glob_library(penumbra_gl_headless gl_headless headless)
target_link_libraries(penumbra_gl_headless PUBLIC PkgConfig::EPOXY PkgConfig::EGL)
