#version 330 core
// Per-fragment diffuse shading, vertex stage: hands the world normal to the fragment stage.
layout(location = 0) in vec3 aPosition;
layout(location = 3) in vec2 aTexcoord;  // the base-colour texture's (0, 0 when absent)
layout(location = 1) in vec3 aNormal;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;
uniform mat3 uNormalMatrix;  // inverse-transpose of uModel's upper 3×3

out vec3 vWorldNormal;

out vec2 vTexcoord;

void main() {
  vTexcoord = aTexcoord;
  vWorldNormal = uNormalMatrix * aNormal;
  gl_Position = uProjection * uView * uModel * vec4(aPosition, 1.0);
}
