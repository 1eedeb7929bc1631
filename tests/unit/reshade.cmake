# Parameterized re-shading (Séquin & Smyrl 1989): the polynomial bake against full PRT re-bakes,
# the selective update, the storage report; the pack chunks that store it.
if(TARGET penumbra_transfer)
  penumbra_add_gtest(reshade_test SOURCES ${PENUMBRA_TEST_DIR}/reshade_test.cpp
    LIBS penumbra_transfer penumbra_runtime penumbra_core LABELS unit)
endif()
if(TARGET penumbra_transfer AND TARGET penumbra_pack_writer)
  penumbra_add_gtest(reshade_pack_test SOURCES ${PENUMBRA_TEST_DIR}/reshade_pack_test.cpp
    LIBS penumbra_transfer penumbra_pack_writer penumbra_runtime penumbra_core ZLIB::ZLIB
    LABELS unit)
  target_include_directories(reshade_pack_test PRIVATE "${PROJECT_SOURCE_DIR}/runtime/src")
endif()
