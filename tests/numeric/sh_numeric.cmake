# High-order SH evaluation and rotation, hard cases with stated tolerances.
penumbra_add_gtest(sh_high_order_test SOURCES ${PENUMBRA_TEST_DIR}/sh_high_order_test.cpp
                   LIBS penumbra_core LABELS numeric)
penumbra_add_gtest(sh_rotation_numeric_test SOURCES ${PENUMBRA_TEST_DIR}/sh_rotation_numeric_test.cpp
                   LIBS penumbra_core LABELS numeric)
penumbra_add_gtest(sh_window_numeric_test SOURCES ${PENUMBRA_TEST_DIR}/sh_window_numeric_test.cpp
                   LIBS penumbra_core LABELS numeric)
