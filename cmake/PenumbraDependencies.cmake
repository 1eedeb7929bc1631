# The bake, the programs and the tests: every dependency a Debian 12 package (third_party_notes/).
# build.sh installs them. The runtime's own are in PenumbraRuntimeDependencies.cmake.
find_package(TBB REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(Imath REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(draco REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(glfw3 3.3 REQUIRED)

# stb (header-only, Debian puts it under /usr/include/stb).
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
add_library(penumbra_stb INTERFACE)
target_include_directories(penumbra_stb SYSTEM INTERFACE "${STB_INCLUDE_DIR}")

# tinygltf: Debian ships the header; we compile it ourselves (bake/src/import) with Draco enabled,
# because Debian's libtinygltf.so is built without TINYGLTF_ENABLE_DRACO.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)

# OpenMesh's exported target names vary between versions; wrap them once.
add_library(penumbra_openmesh INTERFACE)
if(TARGET OpenMeshCore)
  target_link_libraries(penumbra_openmesh INTERFACE OpenMeshCore)
else()
  target_include_directories(penumbra_openmesh SYSTEM INTERFACE ${OPENMESH_INCLUDE_DIRS})
  target_link_libraries(penumbra_openmesh INTERFACE ${OPENMESH_LIBRARIES})
endif()
target_compile_definitions(penumbra_openmesh INTERFACE _USE_MATH_DEFINES)

# Dear ImGui: Debian ships a static libimgui.a and the backend sources as examples.
find_library(IMGUI_LIBRARY imgui)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
set(IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends)

if(PENUMBRA_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(PENUMBRA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
find_package(Eigen3 3.3 NO_MODULE)
