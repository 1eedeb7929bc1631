# penumbra_transfer: per-vertex SH precomputed radiance transfer (Sloan, Kautz & Snyder 2002) with
# Embree 3 rays and TBB threads. Reads bake::MeshObject (bake/import's header only: this stage does
# not need the importers themselves).
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(penumbra_transfer STATIC ${srcs})
add_library(penumbra::transfer ALIAS penumbra_transfer)
target_include_directories(penumbra_transfer
  PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include" "${PROJECT_SOURCE_DIR}/bake/import/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(penumbra_transfer PUBLIC penumbra_core glm::glm PRIVATE embree TBB::tbb)
