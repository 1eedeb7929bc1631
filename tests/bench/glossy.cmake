# penumbra-benchmark-glossy: glossy PRT per frame on the teapot (Sloan, Kautz & Snyder 2002 §6),
# clustered PCA (lighting projected per cluster, N weights per vertex; Sloan, Hall, Hart & Snyder
# 2003) against the whole per-vertex matrix-vector product, orders 3..6, with the compression
# ratio and error of each (clusters, vectors) (Google Benchmark; never a test; docs/GLOSSY.md).
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET penumbra_pack_writer AND TARGET penumbra_env)
  add_executable(penumbra-benchmark-glossy ${PENUMBRA_TEST_DIR}/glossy_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-glossy PRIVATE penumbra_pack_writer penumbra_cpca
    penumbra_transfer penumbra_import penumbra_env penumbra_runtime penumbra_core
    benchmark::benchmark)
  target_compile_definitions(penumbra-benchmark-glossy PRIVATE PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}")
endif()
