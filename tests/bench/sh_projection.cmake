# penumbra-benchmark-sh-projection: SH projection of a 6×512² cube and a 2048×1024 equirect at
# orders 3, 5 and 8, next to a streaming memory-read bound measured in the same run. Not a test.
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET benchmark::benchmark AND TARGET penumbra_core)
  add_executable(penumbra-benchmark-sh-projection ${PENUMBRA_TEST_DIR}/sh_projection_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-sh-projection PRIVATE penumbra_core benchmark::benchmark)
endif()
