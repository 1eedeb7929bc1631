# `penumbra-bake scene --slurm` on a real one-node Slurm cluster that tools/slurm/local_slurm.sh
# starts for this one test and stops after it (munged, slurmctld, slurmd on 127.0.0.1; nothing left
# running, even when the test fails). Release builds only: the tasks are real processes of the
# Release tool, and under ASan the cluster's timing would only slow the suite. Without munge and
# Slurm installed the test is skipped, except under CI=true, where it fails.
if(TARGET penumbra_plan AND CMAKE_BUILD_TYPE STREQUAL "Release")
  add_executable(cli_slurm_test ${PENUMBRA_TEST_DIR}/slurm_test.cpp)
  target_link_libraries(cli_slurm_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest
                                               GTest::gtest_main)
  target_include_directories(cli_slurm_test PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
  target_compile_definitions(cli_slurm_test PRIVATE
    PENUMBRA_DATA_DIR="${PENUMBRA_DATA_DIR}"
    PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_slurm_test penumbra-bake)
  add_test(NAME cli_slurm_test
    COMMAND "${PROJECT_SOURCE_DIR}/tools/slurm/local_slurm.sh" -- $<TARGET_FILE:cli_slurm_test>)
  set_tests_properties(cli_slurm_test PROPERTIES LABELS "cli;slurm" SKIP_RETURN_CODE 77
    TIMEOUT 600 RUN_SERIAL TRUE)
endif()
