#version 330 core
// Per-vertex PRT exit radiance (Sloan, Kautz & Snyder 2002): B = uOutputScale · Σ_i L_i T_i.
//
// Transfer layout in the RGBA32F buffer texture (prt_mesh_buffers.h): the order² coefficients of a
// vertex are cut into G = ceil(order²/4) groups of four, zero-padded. Mono: one texel per group,
// texel g holds T_{4g..4g+3}. RGB: three texels per group holding the twelve floats
// T_{4g,r} T_{4g,g} T_{4g,b} T_{4g+1,r} ... T_{4g+3,b} in order. Vertex v starts at texel
// v·G·channels, indexed by gl_VertexID (the element index for indexed draws).
layout(location = 0) in vec3 aPosition;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;
uniform samplerBuffer uTransfer;
// Radiance SH in the object's bake frame, zero beyond order²: padding terms then add exact zeros.
uniform vec3 uLighting[64];
uniform vec3 uOutputScale;  // albedo, or 1 when the albedo is inside T
uniform int uGroups;        // ceil(order² / 4)
uniform int uChannels;      // 1 or 3

out vec3 vRadiance;

void main() {
  vec3 b = vec3(0.0);
  if (uChannels == 1) {
    int base = gl_VertexID * uGroups;
    for (int g = 0; g < uGroups; ++g) {
      vec4 t = texelFetch(uTransfer, base + g);
      int k = 4 * g;
      b += uLighting[k] * t.x + uLighting[k + 1] * t.y + uLighting[k + 2] * t.z +
           uLighting[k + 3] * t.w;
    }
  } else {
    int base = gl_VertexID * uGroups * 3;
    for (int g = 0; g < uGroups; ++g) {
      vec4 t0 = texelFetch(uTransfer, base + 3 * g);
      vec4 t1 = texelFetch(uTransfer, base + 3 * g + 1);
      vec4 t2 = texelFetch(uTransfer, base + 3 * g + 2);
      int k = 4 * g;
      b += uLighting[k] * t0.xyz + uLighting[k + 1] * vec3(t0.w, t1.xy) +
           uLighting[k + 2] * vec3(t1.zw, t2.x) + uLighting[k + 3] * t2.yzw;
    }
  }
  vRadiance = uOutputScale * b;
  gl_Position = uProjection * uView * uModel * vec4(aPosition, 1.0);
}
