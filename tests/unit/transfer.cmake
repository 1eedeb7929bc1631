# bake/transfer: SH PRT bake (unshadowed, shadowed, interreflected) and its Embree scene.
if(TARGET penumbra_transfer)
  penumbra_add_gtest(prt_bake_test SOURCES ${PENUMBRA_TEST_DIR}/prt_bake_test.cpp
    LIBS penumbra_transfer penumbra_core TBB::tbb LABELS unit)
  penumbra_add_gtest(prt_ray_scene_test SOURCES ${PENUMBRA_TEST_DIR}/prt_ray_scene_test.cpp
    LIBS penumbra_transfer penumbra_core LABELS unit)
endif()
