# penumbra_import: glTF 2.0 (tinygltf compiled here with Draco) and Penumbra's own PLY/OBJ/OFF/STL
# readers (OpenMesh's trusted their headers), and mesh preparation (weld, normals, subdivision).
penumbra_bake_library(penumbra_import import)
target_include_directories(penumbra_import SYSTEM PRIVATE "${TINYGLTF_INCLUDE_DIR}")
# penumbra_io is public: how files are read (regular files only, the confinement root) is its
# input_file.h, and programs that import also check their outputs with its output_paths.h.
target_link_libraries(penumbra_import
  PUBLIC penumbra_core penumbra_io glm::glm
  PRIVATE draco::draco nlohmann_json::nlohmann_json penumbra_stb_impl)
set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/tinygltf_impl.cpp" PROPERTIES
  COMPILE_DEFINITIONS "TINYGLTF_IMPLEMENTATION;TINYGLTF_ENABLE_DRACO;TINYGLTF_NO_STB_IMAGE_WRITE"
  COMPILE_OPTIONS "-w")
