# penumbra::core spherical harmonics: basis, rotation, irradiance/windows, converters.
penumbra_add_gtest(sh_basis_test SOURCES ${PENUMBRA_TEST_DIR}/sh_basis_test.cpp
                   LIBS penumbra_core LABELS unit)
penumbra_add_gtest(sh_rotation_test SOURCES ${PENUMBRA_TEST_DIR}/sh_rotation_test.cpp
                   LIBS penumbra_core LABELS unit)
penumbra_add_gtest(sh_irradiance_test SOURCES ${PENUMBRA_TEST_DIR}/sh_irradiance_test.cpp
                   LIBS penumbra_core LABELS unit)
penumbra_add_gtest(sh_convert_test SOURCES ${PENUMBRA_TEST_DIR}/sh_convert_test.cpp
                   LIBS penumbra_core LABELS unit)
penumbra_add_gtest(sh_lobe_test SOURCES ${PENUMBRA_TEST_DIR}/sh_lobe_test.cpp
                   LIBS penumbra_core LABELS unit)
