# penumbra-benchmark-triple: the glossy triple product per frame (Ng, Ramamoorthi & Hanrahan 2004)
# against lighting terms, cube size and vertices, as vertices per second (Google Benchmark).
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET penumbra_runtime)
  add_executable(penumbra-benchmark-triple ${PENUMBRA_TEST_DIR}/triple_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-triple PRIVATE penumbra_runtime penumbra_core
                                                          benchmark::benchmark)
  target_compile_definitions(penumbra-benchmark-triple PRIVATE PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}")
  if(TARGET penumbra_env)
    target_link_libraries(penumbra-benchmark-triple PRIVATE penumbra_env)
    target_compile_definitions(penumbra-benchmark-triple PRIVATE PENUMBRA_HAVE_ENV=1)
  endif()
endif()
