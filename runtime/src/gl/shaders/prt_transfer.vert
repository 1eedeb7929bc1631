#version 330 core
// Per-vertex PRT exit radiance (Sloan, Kautz & Snyder 2002) through penumbra/gl/prt_transfer.glsl,
// the include engines use in their own programs (linked in as a second vertex shader object).
layout(location = 0) in vec3 aPosition;
layout(location = 3) in vec2 aTexcoord;  // the base-colour texture's (0, 0 when absent)

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;

vec3 penumbraPrtRadiance(int vertexId);

out vec3 vRadiance;

out vec2 vTexcoord;

void main() {
  vTexcoord = aTexcoord;
  vRadiance = penumbraPrtRadiance(gl_VertexID);
  gl_Position = uProjection * uView * uModel * vec4(aPosition, 1.0);
}
