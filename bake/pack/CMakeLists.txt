# penumbra_pack_writer: assembles .pnb packs (docs/PACK_FORMAT.md) that runtime/pack reads, through
# the one private layout header runtime/src/runtime/pack_layout.h. The writer computes its CRC-32s
# with zlib, the reader with its own code: the two are cross-checked.
find_package(ZLIB REQUIRED)
penumbra_bake_library(penumbra_pack_writer pack)
target_include_directories(penumbra_pack_writer PRIVATE "${PROJECT_SOURCE_DIR}/runtime/src")
target_link_libraries(penumbra_pack_writer
  PUBLIC penumbra_core penumbra_runtime penumbra_io penumbra_import penumbra_transfer penumbra_cpca
         glm::glm
  PRIVATE ZLIB::ZLIB Imath::Imath nlohmann_json::nlohmann_json)
