# Parameterized re-shading (Séquin & Smyrl 1989): the polynomial bake against full PRT re-bakes,
# the selective update, the storage report; the pack chunks that store it.
if(TARGET penumbra_transfer)
  penumbra_add_gtest(reshade_test SOURCES ${PENUMBRA_TEST_DIR}/reshade_test.cpp
    LIBS penumbra_transfer penumbra_runtime penumbra_core LABELS unit)
endif()
