# penumbra_plan: scene files (docs/SCENE.md) and the planner that bakes only the effects a scene
# declares: convexity/isolation tests, instance sharing, content hashes for incremental bakes.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(penumbra_plan STATIC ${srcs})
add_library(penumbra::plan ALIAS penumbra_plan)
target_include_directories(penumbra_plan PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                         PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(penumbra_plan
  PUBLIC penumbra_core penumbra_import penumbra_transfer glm::glm
  PRIVATE penumbra_env penumbra_pack_writer penumbra_io nlohmann_json::nlohmann_json)
if(TARGET penumbra_wavelet_bake)
  target_link_libraries(penumbra_plan PRIVATE penumbra_wavelet_bake)
  target_compile_definitions(penumbra_plan PRIVATE PENUMBRA_HAVE_WAVELET_BAKE=1)
endif()
