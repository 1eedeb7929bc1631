# penumbra_inverse: inverse lighting from a photo and known geometry (Marschner & Greenberg 1997):
# lighting bases, the per-pixel operator over the baked transfer, regularised least squares (Eigen)
# with GCV / L-curve and NNLS, the SH lighting JSON reader.
penumbra_bake_library(penumbra_inverse inverse)
if(NOT TARGET Eigen3::Eigen)
  message(FATAL_ERROR "penumbra_inverse needs Eigen 3 (Debian libeigen3-dev, in build.sh)")
endif()
target_link_libraries(penumbra_inverse PUBLIC penumbra_core penumbra_import penumbra_transfer
                                       glm::glm
                                       PRIVATE penumbra_wavelet_bake penumbra_io penumbra_env penumbra_stb_impl Eigen3::Eigen
                                       nlohmann_json::nlohmann_json TBB::tbb)
