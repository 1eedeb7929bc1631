# penumbra_import: glTF/GLB (+Draco) through our own tinygltf build, PLY/OBJ/OFF/STL through OpenMesh
# IO, and mesh preparation (weld, degenerate faces, normals, subdivision).
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(penumbra_import STATIC ${srcs})
add_library(penumbra::import ALIAS penumbra_import)
target_include_directories(penumbra_import PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                           PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_include_directories(penumbra_import SYSTEM PRIVATE "${TINYGLTF_INCLUDE_DIR}")
target_link_libraries(penumbra_import
  PUBLIC penumbra_core glm::glm
  PRIVATE draco::draco penumbra_openmesh nlohmann_json::nlohmann_json penumbra_stb_impl)
# Debian's libtinygltf.so is built without Draco, so tinygltf_impl.cpp compiles the header itself;
# its Draco includes ("draco/compression/decode.h") resolve against libdraco-dev's /usr/include.
set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/tinygltf_impl.cpp" PROPERTIES
  COMPILE_DEFINITIONS "TINYGLTF_IMPLEMENTATION;TINYGLTF_ENABLE_DRACO;TINYGLTF_NO_STB_IMAGE_WRITE"
  COMPILE_OPTIONS "-w")
