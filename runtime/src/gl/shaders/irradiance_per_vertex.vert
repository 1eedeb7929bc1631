#version 330 core
// Per-vertex diffuse shading: B = (ρ/π)·E(n) at each vertex, colour interpolated.
vec3 penumbraIrradiance(vec3 worldNormal);  // sh_irradiance_eval.frag, linked into this stage

layout(location = 0) in vec3 aPosition;
layout(location = 3) in vec2 aTexcoord;  // the base-colour texture's (0, 0 when absent)
layout(location = 1) in vec3 aNormal;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;
uniform mat3 uNormalMatrix;  // inverse-transpose of uModel's upper 3×3
uniform vec3 uAlbedo;        // linear ρ

out vec3 vRadiance;

out vec2 vTexcoord;

void main() {
  vTexcoord = aTexcoord;
  vec3 n = normalize(uNormalMatrix * aNormal);
  vRadiance = uAlbedo * (1.0 / 3.14159265358979324) * penumbraIrradiance(n);
  gl_Position = uProjection * uView * uModel * vec4(aPosition, 1.0);
}
