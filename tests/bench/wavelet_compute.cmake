# penumbra-benchmark-wavelet-compute: the GPU wavelet relight path (gl/wavelet_compute.h, an OpenGL
# 4.3 compute shader) against the CPU relighter on the same synthetic shadowed-like transport as
# penumbra-benchmark-wavelet, on whatever device the headless EGL context gives (llvmpipe on CI; it
# prints GL_RENDERER). Google Benchmark; never a test.
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET penumbra_gl AND TARGET penumbra_gl_headless)
  add_executable(penumbra-benchmark-wavelet-compute ${PENUMBRA_TEST_DIR}/wavelet_compute_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-wavelet-compute PRIVATE
    penumbra_gl penumbra_gl_headless penumbra_runtime penumbra_core benchmark::benchmark)
endif()
