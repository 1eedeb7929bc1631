# penumbra_transfer: Embree scene, ray offsets, direction sets and the SH PRT integrators.
penumbra_bake_library(penumbra_transfer transfer)
target_link_libraries(penumbra_transfer PUBLIC penumbra_core penumbra_import glm::glm
                                        PRIVATE embree TBB::tbb)
