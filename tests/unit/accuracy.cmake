# penumbra-bench accuracy internals: CSV columns, references against analytic cases, and errors
# that theory says cannot grow (wavelet terms, PRT rays, quantization bits).
if(TARGET penumbra_accuracy)
  penumbra_add_gtest(accuracy_test
    SOURCES ${PENUMBRA_TEST_DIR}/accuracy_test.cpp
    LIBS penumbra_accuracy penumbra_env penumbra_import
    LABELS unit)
endif()
