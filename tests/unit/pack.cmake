# The .pnb pack (bake/pack writer, runtime reader) and atomic output files (bake/io).
find_package(ZLIB REQUIRED)
penumbra_add_gtest(pack_roundtrip_test SOURCES ${PENUMBRA_TEST_DIR}/pack_roundtrip_test.cpp
  LIBS penumbra_pack_writer penumbra_runtime ZLIB::ZLIB Imath::Imath LABELS unit)
penumbra_add_gtest(pack_corrupt_test SOURCES ${PENUMBRA_TEST_DIR}/pack_corrupt_test.cpp
  LIBS penumbra_pack_writer penumbra_runtime ZLIB::ZLIB LABELS unit)
# Format 1.2: environment lighting and scene manifest chunks.
penumbra_add_gtest(pack_scene_test SOURCES ${PENUMBRA_TEST_DIR}/pack_scene_test.cpp
  LIBS penumbra_pack_writer penumbra_runtime penumbra_core ZLIB::ZLIB LABELS unit)
# The tests check the private layout header's CRC-32 and half decoding against zlib and Imath.
foreach(t pack_roundtrip_test pack_corrupt_test)
  target_include_directories(${t} PRIVATE "${PROJECT_SOURCE_DIR}/runtime/src")
endforeach()
penumbra_add_gtest(atomic_file_test SOURCES ${PENUMBRA_TEST_DIR}/atomic_file_test.cpp
  LIBS penumbra_io LABELS unit)
# Format 1.3: surface materials, texture coordinates and base-colour images.
penumbra_add_gtest(pack_material_test SOURCES ${PENUMBRA_TEST_DIR}/pack_material_test.cpp
  LIBS penumbra_pack_writer penumbra_runtime ZLIB::ZLIB LABELS unit)
# Format 1.5: glossy transfer matrices and their clustered PCA.
if(TARGET penumbra_cpca)
  penumbra_add_gtest(pack_glossy_test SOURCES ${PENUMBRA_TEST_DIR}/pack_glossy_test.cpp
    LIBS penumbra_pack_writer penumbra_cpca penumbra_transfer penumbra_runtime ZLIB::ZLIB
    LABELS unit)
endif()
