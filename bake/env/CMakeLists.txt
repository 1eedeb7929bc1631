# penumbra_env: HDR environment maps into core::EnvironmentMap (OpenEXR, Radiance .hdr via stb_image;
# equirect, cross, probe and six-face layouts) and float EXR output.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(penumbra_env STATIC ${srcs})
add_library(penumbra::env ALIAS penumbra_env)
target_include_directories(penumbra_env PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                        PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(penumbra_env PUBLIC penumbra_core PRIVATE OpenEXR::OpenEXR penumbra_stb_impl)
