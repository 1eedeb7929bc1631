// Penumbra SH PRT for an engine's own vertex programs (Sloan, Kautz & Snyder 2002): exit radiance
// B = outputScale · Σ_{i < order²} L_i T_i of one vertex. Insert this text after the program's
// #version line (GLSL 3.30 core or later), bind the object's transfer texture to the sampler
// penumbraTransfer (gl::PrtMeshBuffers::transferTexture(), a GL_RGBA32F buffer texture) and the
// block PenumbraPrtLighting to a buffer laid out as gl::PrtLightingBlock (penumbra/gl/
// prt_lighting_block.h, std140), then call penumbraPrtRadiance(gl_VertexID).
//
// Transfer layout (gl/prt_mesh_buffers.h): a vertex's order² coefficients are cut into
// G = ceil(order²/4) groups of four, zero-padded. Mono: one texel per group, texel g holds
// T_{4g..4g+3}. RGB: three texels per group holding T_{4g,r} T_{4g,g} T_{4g,b} T_{4g+1,r} ...
// T_{4g+3,b}. Vertex v starts at texel v·G·channels.
//
// Lighting: radiance SH (core/sh.h basis: real, orthonormal, index l(l+1)+m, Condon–Shortley
// phase; radiance, no 1/π) in the object's bake frame, zero beyond order², so padding adds zeros.

layout(std140) uniform PenumbraPrtLighting {
  vec4 penumbraLighting[64];  // RGB per coefficient; w unused
  vec4 penumbraOutputScale;   // RGB: albedo, or 1 when the albedo is inside T; w unused
  ivec4 penumbraLayout;       // x: groups G, y: channels (1 or 3); z, w unused
};
uniform samplerBuffer penumbraTransfer;

vec3 penumbraPrtRadiance(int vertexId) {
  int groups = penumbraLayout.x;
  vec3 b = vec3(0.0);
  if (penumbraLayout.y == 1) {
    int base = vertexId * groups;
    for (int g = 0; g < groups; ++g) {
      vec4 t = texelFetch(penumbraTransfer, base + g);
      int k = 4 * g;
      b += penumbraLighting[k].rgb * t.x + penumbraLighting[k + 1].rgb * t.y +
           penumbraLighting[k + 2].rgb * t.z + penumbraLighting[k + 3].rgb * t.w;
    }
  } else {
    int base = vertexId * groups * 3;
    for (int g = 0; g < groups; ++g) {
      vec4 t0 = texelFetch(penumbraTransfer, base + 3 * g);
      vec4 t1 = texelFetch(penumbraTransfer, base + 3 * g + 1);
      vec4 t2 = texelFetch(penumbraTransfer, base + 3 * g + 2);
      int k = 4 * g;
      b += penumbraLighting[k].rgb * t0.xyz + penumbraLighting[k + 1].rgb * vec3(t0.w, t1.xy) +
           penumbraLighting[k + 2].rgb * vec3(t1.zw, t2.x) + penumbraLighting[k + 3].rgb * t2.yzw;
    }
  }
  return penumbraOutputScale.rgb * b;
}
