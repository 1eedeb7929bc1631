#version 330 core
// Per-fragment diffuse shading: B = (ρ/π)·E(n) with the interpolated normal renormalised, times the
// surface's base colour (surface_material.frag).
vec3 penumbraIrradiance(vec3 worldNormal);  // sh_irradiance_eval.frag, linked into this stage
vec4 penumbraSurface(vec3 radiance, vec2 uv);

in vec3 vWorldNormal;
in vec2 vTexcoord;
uniform vec3 uAlbedo;  // linear ρ (baseColorFactor with a texture)
layout(location = 0) out vec4 fColor;

void main() {
  vec3 n = normalize(vWorldNormal);
  fColor = penumbraSurface(uAlbedo * (1.0 / 3.14159265358979324) * penumbraIrradiance(n), vTexcoord);
}
