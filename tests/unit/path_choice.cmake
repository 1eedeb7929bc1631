# Per-object path choice (SH order or wavelet terms) from the lighting's spectrum.
if(TARGET penumbra_env)
  penumbra_add_gtest(path_choice_test
    SOURCES ${PENUMBRA_TEST_DIR}/path_choice_test.cpp
    LIBS penumbra_runtime penumbra_env penumbra_core
    LABELS unit)
endif()
