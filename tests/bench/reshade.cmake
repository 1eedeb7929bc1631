# penumbra-benchmark-reshade: an albedo edit re-evaluated from the re-shading expression against a
# full interreflected re-bake of the same 100-object room (Google Benchmark; never a test).
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET penumbra_transfer)
  add_executable(penumbra-benchmark-reshade ${PENUMBRA_TEST_DIR}/reshade_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-reshade PRIVATE penumbra_transfer penumbra_runtime
                                                           penumbra_core benchmark::benchmark)
  target_include_directories(penumbra-benchmark-reshade PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
endif()
