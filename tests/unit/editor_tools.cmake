# The editor's ground truth (bake::ReferenceRadiance), its per-object error estimate
# (runtime::estimateShTransferError) and its window-independent parts (layout, plot ticks, the
# scene file's lighting setup), tested without a window.
if(TARGET penumbra_transfer)
  penumbra_add_gtest(reference_radiance_test SOURCES ${PENUMBRA_TEST_DIR}/reference_radiance_test.cpp
    LIBS penumbra_transfer penumbra_core LABELS unit)
endif()
penumbra_add_gtest(transfer_error_test SOURCES ${PENUMBRA_TEST_DIR}/transfer_error_test.cpp
  LIBS penumbra_runtime penumbra_core LABELS unit)
if(TARGET penumbra-editor AND TARGET penumbra_io)
  set(editor_src "${PROJECT_SOURCE_DIR}/editor/src")
  penumbra_add_gtest(editor_logic_test SOURCES ${PENUMBRA_TEST_DIR}/editor_logic_test.cpp
    "${editor_src}/layout.cpp" "${editor_src}/plot_ticks.cpp" "${editor_src}/lighting_setup.cpp"
    LIBS penumbra_io penumbra_core nlohmann_json::nlohmann_json LABELS unit)
  target_include_directories(editor_logic_test PRIVATE "${editor_src}")
endif()
