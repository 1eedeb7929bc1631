# The path chooser's wavelet cost model on the device that runs the product (CPU or GPU).
if(TARGET penumbra_runtime)
  penumbra_add_gtest(path_choice_device_test
    SOURCES ${PENUMBRA_TEST_DIR}/path_choice_device_test.cpp
    LIBS penumbra_runtime penumbra_core LABELS unit)
endif()
