# penumbra-benchmark-wavelet: per-frame wavelet relighting (top-k selection + light-major sparse
# product) against terms, next to the measured memory bound, Eigen's SparseMatrix and Ng 2003's
# published rate (Google Benchmark; never a test).
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET penumbra_runtime AND TARGET Eigen3::Eigen)
  add_executable(penumbra-benchmark-wavelet ${PENUMBRA_TEST_DIR}/wavelet_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-wavelet PRIVATE penumbra_runtime penumbra_core
                                                           Eigen3::Eigen benchmark::benchmark)
  target_compile_definitions(penumbra-benchmark-wavelet PRIVATE PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}")
  if(TARGET penumbra_env)
    target_link_libraries(penumbra-benchmark-wavelet PRIVATE penumbra_env)
    target_compile_definitions(penumbra-benchmark-wavelet PRIVATE PENUMBRA_HAVE_ENV=1)
  endif()
endif()
