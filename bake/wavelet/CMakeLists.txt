# penumbra_wavelet_bake: all-frequency wavelet transport (cube-texel visibility rows, image
# relighting views).
penumbra_bake_library(penumbra_wavelet_bake wavelet)
target_link_libraries(penumbra_wavelet_bake PUBLIC penumbra_transfer penumbra_core glm::glm
                                            PRIVATE TBB::tbb)
