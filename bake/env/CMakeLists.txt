# penumbra_env: HDR environment maps into core::EnvironmentMap (OpenEXR, Radiance .hdr via stb_image;
# equirect, cross, probe and six-face layouts), float EXR and PNG output.
penumbra_bake_library(penumbra_env env)
# penumbra_io is public for the same reason as penumbra_import's (input_file.h, output_paths.h).
target_link_libraries(penumbra_env PUBLIC penumbra_core penumbra_io
                                   PRIVATE OpenEXR::OpenEXR penumbra_stb_impl)
