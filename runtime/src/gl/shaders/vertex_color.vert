#version 330 core
// Per-vertex linear colours computed on the CPU each frame (the wavelet relighter's output),
// streamed into attribute 2 (streamed_color_mesh.h), passed to the fragment stage as they are.
layout(location = 0) in vec3 aPosition;
layout(location = 3) in vec2 aTexcoord;  // the base-colour texture's (0, 0 when absent)
layout(location = 2) in vec3 aColor;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;
uniform vec3 uColorScale;  // baseColorFactor for a textured hero (its rows are baked for ρ = 1)

out vec3 vRadiance;

out vec2 vTexcoord;

void main() {
  vTexcoord = aTexcoord;
  vRadiance = uColorScale * aColor;
  gl_Position = uProjection * uView * uModel * vec4(aPosition, 1.0);
}
