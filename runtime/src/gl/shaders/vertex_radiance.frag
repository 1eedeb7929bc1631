#version 330 core
// Writes the interpolated per-vertex exit radiance (linear, unclamped) to an RGBA32F target.
in vec3 vRadiance;
layout(location = 0) out vec4 fColor;

void main() { fColor = vec4(vRadiance, 1.0); }
