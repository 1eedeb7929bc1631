# penumbra-benchmark-sh-projection: SH projection of a 6×512² cube and a 2048×1024 equirect at
# orders 3, 5 and 8 (structured and reference paths), next to a streaming memory-read bound
# measured in the same run. Not a test.
#
# PENUMBRA_GOOGLE_SH_SOURCE: a checkout of google/spherical-harmonics (or a bare git mirror of it,
# read with `git archive` at configure time into the build tree) to time its ProjectEnvironment
# on the same map in the same run. Its sources are compiled into this benchmark only; nothing of
# it enters the libraries or the repository.
set(PENUMBRA_GOOGLE_SH_SOURCE "" CACHE PATH
    "google/spherical-harmonics sources (checkout or bare git mirror) for the projection benchmark")
if(PENUMBRA_BUILD_BENCHMARKS AND TARGET benchmark::benchmark AND TARGET penumbra_core)
  add_executable(penumbra-benchmark-sh-projection ${PENUMBRA_TEST_DIR}/sh_projection_benchmark.cpp)
  target_link_libraries(penumbra-benchmark-sh-projection PRIVATE penumbra_core benchmark::benchmark)
  if(PENUMBRA_GOOGLE_SH_SOURCE)
    set(google_sh "${PENUMBRA_GOOGLE_SH_SOURCE}")
    if(NOT EXISTS "${google_sh}/sh/spherical_harmonics.cc" AND EXISTS "${google_sh}/HEAD")
      set(google_sh "${CMAKE_CURRENT_BINARY_DIR}/google-spherical-harmonics")
      file(MAKE_DIRECTORY "${google_sh}")
      execute_process(
        COMMAND git --git-dir=${PENUMBRA_GOOGLE_SH_SOURCE} archive --format=tar HEAD sh
        COMMAND tar -x -C "${google_sh}"
        RESULT_VARIABLE extract_result)
      if(NOT extract_result EQUAL 0)
        message(FATAL_ERROR "PENUMBRA_GOOGLE_SH_SOURCE: cannot read sh/ from ${PENUMBRA_GOOGLE_SH_SOURCE}")
      endif()
    endif()
    if(NOT EXISTS "${google_sh}/sh/spherical_harmonics.cc" OR NOT TARGET Eigen3::Eigen)
      message(FATAL_ERROR "PENUMBRA_GOOGLE_SH_SOURCE: no sh/spherical_harmonics.cc in "
                          "${PENUMBRA_GOOGLE_SH_SOURCE}, or Eigen3 missing")
    endif()
    set(google_sources "${google_sh}/sh/spherical_harmonics.cc" "${google_sh}/sh/default_image.cc")
    set_source_files_properties(${google_sources} PROPERTIES COMPILE_OPTIONS "-w")
    target_sources(penumbra-benchmark-sh-projection PRIVATE ${google_sources})
    target_include_directories(penumbra-benchmark-sh-projection SYSTEM PRIVATE "${google_sh}")
    target_link_libraries(penumbra-benchmark-sh-projection PRIVATE Eigen3::Eigen)
    target_compile_definitions(penumbra-benchmark-sh-projection PRIVATE PENUMBRA_HAVE_GOOGLE_SH=1)
  endif()
endif()
