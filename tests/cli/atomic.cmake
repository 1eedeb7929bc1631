# Atomic outputs: penumbra-bake killed (SIGKILL) at random moments leaves the previous output
# byte-identical and no temporary files.
penumbra_add_gtest(cli_atomic_test SOURCES ${PENUMBRA_TEST_DIR}/atomic_test.cpp LIBS "" LABELS cli)
target_compile_definitions(cli_atomic_test PRIVATE PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
add_dependencies(cli_atomic_test penumbra-bake)
