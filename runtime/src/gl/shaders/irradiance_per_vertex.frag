#version 330 core
// Per-vertex irradiance shading, fragment stage: the interpolated exit radiance times the base
// colour (surface_material.frag), linear and unclamped, to an RGBA32F target.
vec4 penumbraSurface(vec3 radiance, vec2 uv);

in vec3 vRadiance;
in vec2 vTexcoord;
layout(location = 0) out vec4 fColor;

void main() { fColor = penumbraSurface(vRadiance, vTexcoord); }
