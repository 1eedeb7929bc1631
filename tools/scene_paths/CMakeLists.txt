# tools/scene_paths: penumbra-scene-paths, the path table of a baked scene under each of its maps.
if(NOT TARGET penumbra_runtime)
  return()
endif()
add_executable(penumbra-scene-paths scene_paths.cpp)
target_link_libraries(penumbra-scene-paths PRIVATE penumbra_runtime nlohmann_json::nlohmann_json)
