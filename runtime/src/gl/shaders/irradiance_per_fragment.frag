#version 330 core
// Per-fragment diffuse shading: B = (ρ/π)·E(n) with the interpolated normal renormalised.
vec3 penumbraIrradiance(vec3 worldNormal);  // sh_irradiance_eval.frag, linked into this stage

in vec3 vWorldNormal;
uniform vec3 uAlbedo;  // linear ρ
layout(location = 0) out vec4 fColor;

void main() {
  vec3 n = normalize(vWorldNormal);
  fColor = vec4(uAlbedo * (1.0 / 3.14159265358979324) * penumbraIrradiance(n), 1.0);
}
