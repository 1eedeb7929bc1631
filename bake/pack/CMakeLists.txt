# penumbra_pack_writer: assembles .pnb packs (docs/PACK_FORMAT.md) that runtime/pack reads. The
# writer computes its CRC-32s with zlib, the reader with its own code: the two are cross-checked.
find_package(ZLIB REQUIRED)
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(penumbra_pack_writer STATIC ${srcs})
target_include_directories(penumbra_pack_writer PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                                   "${PROJECT_SOURCE_DIR}/bake/import/include")
# The byte layout shared with the reader (runtime/pack_layout.h), private to both.
target_include_directories(penumbra_pack_writer PRIVATE "${PROJECT_SOURCE_DIR}/runtime/src")
target_link_libraries(penumbra_pack_writer
  PUBLIC penumbra_core penumbra_runtime penumbra_io glm::glm
  PRIVATE ZLIB::ZLIB Imath::Imath nlohmann_json::nlohmann_json)
