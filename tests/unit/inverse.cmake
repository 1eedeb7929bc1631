# bake/inverse: inverse lighting's solver (NNLS, streamed QR, GSVD, GCV / L-curve, non-negativity),
# ratio relighting, its lighting bases and its per-pixel operator.
if(TARGET penumbra_inverse)
  penumbra_add_gtest(inverse_solver_test SOURCES ${PENUMBRA_TEST_DIR}/inverse_solver_test.cpp
    LIBS penumbra_inverse penumbra_core LABELS unit)
  penumbra_add_gtest(inverse_operator_test SOURCES ${PENUMBRA_TEST_DIR}/inverse_operator_test.cpp
    LIBS penumbra_inverse penumbra_scene penumbra_stb_impl penumbra_core LABELS unit)
endif()
