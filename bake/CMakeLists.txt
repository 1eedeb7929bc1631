# bake/: the offline side. One library per stage of the data flow (docs/ARCHITECTURE.md), then the
# penumbra-bake program in cli/. Every library is installed in the Penumbra package's bake set
# (Penumbra::bake links them all).

# penumbra_bake_library(NAME DIR): STATIC library of DIR/src/*.cpp with DIR/include public (in the
# tree and installed) and DIR/src private, also Penumbra::bake_<DIR>; called from DIR.
function(penumbra_bake_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  add_library(${name} STATIC ${srcs})
  add_library(penumbra::${dir} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME bake_${dir})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
  set_property(GLOBAL APPEND PROPERTY PENUMBRA_BAKE_LIBRARIES ${name})
endfunction()

foreach(part stb io env import pack transfer cpca wavelet plan inverse cli)
  add_subdirectory(${part})
endforeach()

# Penumbra::bake: every bake library at once.
get_property(libs GLOBAL PROPERTY PENUMBRA_BAKE_LIBRARIES)
add_library(penumbra_bake INTERFACE)
add_library(Penumbra::bake ALIAS penumbra_bake)
set_target_properties(penumbra_bake PROPERTIES EXPORT_NAME bake)
target_link_libraries(penumbra_bake INTERFACE ${libs})
