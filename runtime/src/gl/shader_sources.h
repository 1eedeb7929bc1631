// The GLSL files under shaders/, embedded at build time by cmake/PenumbraEmbed.cmake.
#pragma once

namespace penumbra::gl::shaders {

extern const char* const k_sh_irradiance_eval_frag;  // function library, no main()
extern const char* const k_irradiance_per_vertex_vert;
extern const char* const k_irradiance_per_vertex_frag;
extern const char* const k_irradiance_per_fragment_vert;
extern const char* const k_irradiance_per_fragment_frag;
extern const char* const k_environment_background_vert;
extern const char* const k_environment_background_frag;
extern const char* const k_prt_transfer_vert;
extern const char* const k_prt_transfer_glsl;  // penumbra/gl/prt_transfer.glsl, no #version
extern const char* const k_vertex_color_vert;
extern const char* const k_vertex_radiance_frag;   // PRT and streamed colours
extern const char* const k_surface_material_frag;  // function library, no main(), every program
extern const char* const k_glossy_transfer_vert;   // glossy PRT (glossy_shading.h)
extern const char* const k_wavelet_product_comp;   // GL 4.3 (wavelet_compute.h)

}  // namespace penumbra::gl::shaders
