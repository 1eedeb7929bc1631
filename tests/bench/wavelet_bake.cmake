# penumbra-benchmark-wavelet-bake: wavelet transport bake seconds per vertex at N = 8..64 on the
# bunny, next to raw Embree rtcOccluded1M on the same number of rays (Google Benchmark; never a test).
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET penumbra_wavelet_bake AND TARGET penumbra_import)
  add_executable(penumbra-benchmark-wavelet-bake ${PENUMBRA_TEST_DIR}/wavelet_bake_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-wavelet-bake PRIVATE penumbra_wavelet_bake penumbra_import
                                                                penumbra_core embree benchmark::benchmark)
  target_compile_definitions(penumbra-benchmark-wavelet-bake PRIVATE
                             PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}")
endif()
