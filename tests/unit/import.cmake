# bake/import: glTF/GLB (+Draco) and PLY/OBJ/OFF/STL importers, hostile input, malformed-input errors, mesh preparation.
penumbra_add_gtest(import_gltf_test SOURCES ${PENUMBRA_TEST_DIR}/import_gltf_test.cpp
                   LIBS penumbra_import nlohmann_json::nlohmann_json penumbra_stb_impl LABELS unit)
penumbra_add_gtest(import_mesh_formats_test SOURCES ${PENUMBRA_TEST_DIR}/import_mesh_formats_test.cpp
                   LIBS penumbra_import LABELS unit)
penumbra_add_gtest(import_malformed_test SOURCES ${PENUMBRA_TEST_DIR}/import_malformed_test.cpp
                   LIBS penumbra_import LABELS unit)
penumbra_add_gtest(mesh_prep_test SOURCES ${PENUMBRA_TEST_DIR}/mesh_prep_test.cpp
                   LIBS penumbra_import LABELS unit)
penumbra_add_gtest(import_hostile_test SOURCES ${PENUMBRA_TEST_DIR}/import_hostile_test.cpp
                   LIBS penumbra_import penumbra_io nlohmann_json::nlohmann_json LABELS unit)
# glTF materials through import and the PRT bake, on files the test writes.
penumbra_add_gtest(material_bake_test SOURCES ${PENUMBRA_TEST_DIR}/material_bake_test.cpp
                   LIBS penumbra_import penumbra_transfer nlohmann_json::nlohmann_json
                        penumbra_stb_impl LABELS unit)
