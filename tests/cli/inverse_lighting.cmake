# Bad inputs of `penumbra-bake inverse-lighting` and `penumbra-render --ratio-photo` (no GL needed).
if(TARGET penumbra-bake)
  penumbra_add_gtest(cli_inverse_lighting_test
    SOURCES ${PENUMBRA_TEST_DIR}/inverse_lighting_cli_test.cpp
    LIBS penumbra_env penumbra_stb_impl penumbra_core LABELS cli)
  target_compile_definitions(cli_inverse_lighting_test PRIVATE
    PENUMBRA_BAKE="$<TARGET_FILE:penumbra-bake>")
  add_dependencies(cli_inverse_lighting_test penumbra-bake)
  if(TARGET penumbra-render)
    target_compile_definitions(cli_inverse_lighting_test PRIVATE
      PENUMBRA_RENDER="$<TARGET_FILE:penumbra-render>")
    add_dependencies(cli_inverse_lighting_test penumbra-render)
  endif()
endif()
