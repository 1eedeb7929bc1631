#version 330 core
// Per-vertex linear colours computed on the CPU each frame (the wavelet relighter's output),
// streamed into attribute 2 (streamed_color_mesh.h), passed to the fragment stage as they are.
layout(location = 0) in vec3 aPosition;
layout(location = 2) in vec3 aColor;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;

out vec3 vRadiance;

void main() {
  vRadiance = aColor;
  gl_Position = uProjection * uView * uModel * vec4(aPosition, 1.0);
}
