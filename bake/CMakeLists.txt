# bake/: the offline side. One library per stage of the data flow (docs/ARCHITECTURE.md), then the
# penumbra-bake program in cli/.
foreach(part stb io env import pack transfer wavelet plan cli)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
