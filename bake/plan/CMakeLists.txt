# penumbra_plan: scene files (docs/SCENE.md) and the planner that bakes only the effects a scene
# declares: convexity/isolation tests, instance sharing, content hashes for incremental bakes.
penumbra_bake_library(penumbra_plan plan)
target_link_libraries(penumbra_plan
  PUBLIC penumbra_core penumbra_import penumbra_transfer glm::glm
  PRIVATE penumbra_env penumbra_pack_writer penumbra_wavelet_bake penumbra_io
          nlohmann_json::nlohmann_json)
target_compile_definitions(penumbra_plan PRIVATE PENUMBRA_HAVE_WAVELET_BAKE=1)
