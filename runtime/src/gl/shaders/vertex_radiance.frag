#version 330 core
// Writes the interpolated per-vertex exit radiance (linear, unclamped) times the surface's base
// colour (surface_material.frag) to an RGBA32F target.
vec4 penumbraSurface(vec3 radiance, vec2 uv);

in vec3 vRadiance;
in vec2 vTexcoord;
layout(location = 0) out vec4 fColor;

void main() { fColor = penumbraSurface(vRadiance, vTexcoord); }
