# penumbra_io: output files written so that a crash or a failed write never leaves a half-written
# or truncated file where the old one was (JSON, CSV, PNG, EXR and .pnb outputs all go through it).
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(penumbra_io STATIC ${srcs})
target_include_directories(penumbra_io PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(penumbra_io PUBLIC penumbra_core)
