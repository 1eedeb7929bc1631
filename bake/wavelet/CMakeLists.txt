# penumbra_wavelet_bake: all-frequency wavelet transport (cube-texel visibility rows, image
# relighting views) and reflectance fields (imported basis images, synthetic capture).
penumbra_bake_library(penumbra_wavelet_bake wavelet)
target_link_libraries(penumbra_wavelet_bake PUBLIC penumbra_transfer penumbra_core glm::glm
                                            PRIVATE TBB::tbb penumbra_env penumbra_io
                                                    nlohmann_json::nlohmann_json)
