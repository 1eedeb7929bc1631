# Hard numeric cases (docs/RELIABILITY.md): a 10^6:1 single-texel sun under the auto window, bad
# texels through the loader, extreme map sizes, float vs double accumulation, degenerate meshes
# through import + preparation + PRT. Each tolerance is stated next to its assertion.
penumbra_add_gtest(robust_sun_window_test SOURCES ${PENUMBRA_TEST_DIR}/robust_sun_window_test.cpp
  LIBS penumbra_core LABELS numeric)
penumbra_add_gtest(robust_env_values_test SOURCES ${PENUMBRA_TEST_DIR}/robust_env_values_test.cpp
  LIBS penumbra_env penumbra_core OpenEXR::OpenEXR LABELS numeric)
penumbra_add_gtest(robust_accumulation_test
  SOURCES ${PENUMBRA_TEST_DIR}/robust_accumulation_test.cpp LIBS penumbra_core LABELS numeric)
if(TARGET penumbra_transfer)
  penumbra_add_gtest(robust_mesh_test SOURCES ${PENUMBRA_TEST_DIR}/robust_mesh_test.cpp
    LIBS penumbra_import penumbra_transfer penumbra_core LABELS numeric)
endif()
