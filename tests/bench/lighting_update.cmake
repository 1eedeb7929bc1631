# penumbra-benchmark-lighting-update: a game's per-frame lighting update (a captured 6×64² cube →
# SH, Haar, spectrum, 200-term selection) through scene::Scene, one thread (Google Benchmark;
# never a test). Needs an EGL context (llvmpipe is enough: nothing timed draws).
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET penumbra_scene AND TARGET penumbra_gl_headless
   AND TARGET penumbra_pack_writer AND TARGET penumbra_env)
  add_executable(penumbra-benchmark-lighting-update ${PENUMBRA_TEST_DIR}/lighting_update_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-lighting-update PRIVATE
    penumbra_scene penumbra_gl_headless penumbra_pack_writer penumbra_env penumbra_runtime penumbra_core
    benchmark::benchmark)
  target_compile_definitions(penumbra-benchmark-lighting-update PRIVATE
                             PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}")
endif()
