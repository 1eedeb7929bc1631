# bake/transfer: SH PRT bake (unshadowed, shadowed, interreflected) and its Embree scene.
if(TARGET penumbra_transfer)
  penumbra_add_gtest(prt_bake_test SOURCES ${PENUMBRA_TEST_DIR}/prt_bake_test.cpp
    LIBS penumbra_transfer penumbra_core TBB::tbb LABELS unit)
  penumbra_add_gtest(prt_ray_scene_test SOURCES ${PENUMBRA_TEST_DIR}/prt_ray_scene_test.cpp
    LIBS penumbra_transfer penumbra_core LABELS unit)
endif()
# Glossy transfer matrices (Sloan, Kautz & Snyder 2002 §6) and their clustered PCA.
if(TARGET penumbra_transfer AND TARGET penumbra_cpca)
  penumbra_add_gtest(glossy_bake_test SOURCES ${PENUMBRA_TEST_DIR}/glossy_bake_test.cpp
    LIBS penumbra_transfer penumbra_core LABELS unit)
endif()
if(TARGET penumbra_cpca AND TARGET Eigen3::Eigen)
  penumbra_add_gtest(cpca_test SOURCES ${PENUMBRA_TEST_DIR}/cpca_test.cpp
    LIBS penumbra_cpca penumbra_transfer penumbra_core Eigen3::Eigen LABELS unit)
endif()
