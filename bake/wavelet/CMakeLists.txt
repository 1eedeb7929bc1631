# penumbra_wavelet_bake: all-frequency wavelet transport (Ng, Ramamoorthi & Hanrahan 2003) — per-vertex
# or per-pixel transport rows over a 6×N×N cube traced with Embree (bake/transfer's RayScene), Haar
# transformed, quantized and stored light-major by core's WaveletTransportBuilder.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(penumbra_wavelet_bake STATIC ${srcs})
add_library(penumbra::wavelet_bake ALIAS penumbra_wavelet_bake)
target_include_directories(penumbra_wavelet_bake
  PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(penumbra_wavelet_bake PUBLIC penumbra_transfer penumbra_core glm::glm
                                            PRIVATE TBB::tbb)
