# End-to-end: `penumbra-bench accuracy --quick` writes its CSVs, plots and summary; exit codes.
if(TARGET penumbra-bench)
  penumbra_add_gtest(bench_cli_test
    SOURCES ${PENUMBRA_TEST_DIR}/bench_cli_test.cpp
    LABELS cli)
  target_compile_definitions(bench_cli_test PRIVATE PENUMBRA_BENCH="$<TARGET_FILE:penumbra-bench>")
  add_dependencies(bench_cli_test penumbra-bench)
endif()
