# penumbra-bake: the pipeline CLI. One file per subcommand, registered in main.cpp.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_executable(penumbra-bake ${srcs})
target_link_libraries(penumbra-bake PRIVATE penumbra_core penumbra_runtime penumbra_env
                                            penumbra_import penumbra_transfer penumbra_wavelet_bake
                                            penumbra_pack_writer penumbra_io penumbra_plan
                                            penumbra_inverse
                                            CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(penumbra-bake PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
# The renderer's camera syntax (penumbra/scene/camera.h, GLM only): only camera.o is linked from
# the scene layer, so no GL library is loaded.
target_link_libraries(penumbra-bake PRIVATE penumbra_scene)
