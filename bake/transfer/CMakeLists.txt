# penumbra_transfer: Embree scene, ray offsets, direction sets, the SH PRT integrators and the
# parameterized re-shading bake (its expression type is runtime's, runtime/reshade.h).
penumbra_bake_library(penumbra_transfer transfer)
target_link_libraries(penumbra_transfer PUBLIC penumbra_core penumbra_runtime penumbra_import glm::glm
                                        PRIVATE embree TBB::tbb)
