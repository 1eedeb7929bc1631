# penumbra-bake: the pipeline CLI. One file per subcommand, registered in main.cpp.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_executable(penumbra-bake ${srcs})
target_link_libraries(penumbra-bake PRIVATE penumbra_core penumbra_runtime penumbra_env
                                            penumbra_import penumbra_transfer penumbra_wavelet_bake
                                            penumbra_pack_writer penumbra_io penumbra_plan
                                            penumbra_inverse
                                            CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(penumbra-bake PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
# Every subcommand parses CLI11 and nlohmann-json: precompiled once, that was about 40 % of each
# file's compile time (docs/RELIABILITY.md, "CI time"). The revision goes to cli_common.cpp alone
# (cmake/PenumbraVersion.cmake), so a commit rebuilds one file, not the header or the subcommands.
target_precompile_headers(penumbra-bake PRIVATE
  <CLI/CLI.hpp> <nlohmann/json.hpp> <glm/vec3.hpp>
  <chrono> <filesystem> <functional> <map> <memory> <mutex> <string> <vector>)
set_target_properties(penumbra-bake PROPERTIES
  PENUMBRA_VERSION_SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/src/cli_common.cpp")
# The renderer's camera syntax (penumbra/scene/camera.h, GLM only): only camera.o is linked from
# the scene layer, so no GL library is loaded.
target_link_libraries(penumbra-bake PRIVATE penumbra_scene)
