# bake/wavelet: all-frequency wavelet transport bake (Ng, Ramamoorthi & Hanrahan 2003) and the 1.1
# pack chunks that store it.
if(TARGET penumbra_wavelet_bake AND TARGET penumbra_env AND TARGET penumbra_import)
  penumbra_add_gtest(wavelet_bake_test SOURCES ${PENUMBRA_TEST_DIR}/wavelet_bake_test.cpp
    LIBS penumbra_wavelet_bake penumbra_pack_writer penumbra_runtime penumbra_env penumbra_import
         penumbra_core LABELS unit)
  penumbra_add_gtest(wavelet_bake_pack_test SOURCES ${PENUMBRA_TEST_DIR}/wavelet_bake_pack_test.cpp
    LIBS penumbra_pack_writer penumbra_runtime penumbra_core LABELS unit)
  target_include_directories(wavelet_bake_pack_test PRIVATE "${PROJECT_SOURCE_DIR}/runtime/src")
endif()
# Reflectance fields (Masselus et al. 2003): synthetic capture, import, transport, relighting.
if(TARGET penumbra_wavelet_bake AND TARGET penumbra_env)
  penumbra_add_gtest(reflectance_field_test SOURCES ${PENUMBRA_TEST_DIR}/reflectance_field_test.cpp
    LIBS penumbra_wavelet_bake penumbra_env penumbra_runtime penumbra_core
         nlohmann_json::nlohmann_json LABELS unit)
  # light_field_test: 4D incident light fields (position cells × direction patches) captured,
  # imported and relit through the separable Haar, against a direct render.
  penumbra_add_gtest(light_field_test SOURCES ${PENUMBRA_TEST_DIR}/light_field_test.cpp
    LIBS penumbra_wavelet_bake penumbra_env penumbra_runtime penumbra_core
         nlohmann_json::nlohmann_json LABELS unit)
endif()
