# penumbra-benchmark-prt: shadowed/interreflected PRT bake throughput on the Stanford bunny next to
# raw Embree occlusion on the same rays (Google Benchmark; never a test).
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET penumbra_transfer)
  add_executable(penumbra-benchmark-prt ${PENUMBRA_TEST_DIR}/prt_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-prt PRIVATE penumbra_transfer penumbra_core embree
                                                       TBB::tbb benchmark::benchmark)
  target_compile_definitions(penumbra-benchmark-prt PRIVATE PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}")
endif()
