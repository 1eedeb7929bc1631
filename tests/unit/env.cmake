# Environment maps: core geometry (equirect, cube), resampling, SH projection, and bake/env loading.
# A test is registered once its source exists, so a half-written area never breaks configuration.
function(penumbra_env_test name)
  set(src "${PENUMBRA_TEST_DIR}/${name}.cpp")
  if(EXISTS "${src}" AND TARGET penumbra_env)
    penumbra_add_gtest(${name} SOURCES "${src}" LIBS ${ARGN} LABELS unit)
  endif()
endfunction()
penumbra_env_test(cube_geometry_test penumbra_core)
penumbra_env_test(env_equirect_test penumbra_core OpenEXR::OpenEXR)
penumbra_env_test(env_layout_test penumbra_env penumbra_core OpenEXR::OpenEXR)
penumbra_env_test(env_loader_test penumbra_env penumbra_core OpenEXR::OpenEXR)
penumbra_env_test(env_bad_input_test penumbra_env penumbra_core OpenEXR::OpenEXR)
penumbra_env_test(projection_test penumbra_env penumbra_core)
