#version 330 core
// The surface's base colour per fragment (glTF 2.0 §3.9), linked into every Penumbra fragment
// program: exit radiance × the base-colour texture's linear RGB (an sRGB texture: the GPU decodes
// it), alpha = base alpha × the texture's; MASK discards below the cutoff, BLEND returns the
// alpha for the blend stage (src alpha, one minus src alpha), OPAQUE returns 1.
uniform sampler2D uBaseColorTexture;  // texture unit 1
uniform int uSurfaceFlags;            // bit 0 textured, bit 1 MASK, bit 2 BLEND
uniform float uAlphaCutoff;
uniform float uBaseAlpha;             // baseColorFactor.a

vec4 penumbraSurface(vec3 radiance, vec2 uv) {
  vec4 base = vec4(1.0);
  if ((uSurfaceFlags & 1) != 0) base = texture(uBaseColorTexture, uv);
  float alpha = uBaseAlpha * base.a;
  if ((uSurfaceFlags & 2) != 0 && alpha < uAlphaCutoff) discard;
  return vec4(radiance * base.rgb, (uSurfaceFlags & 4) != 0 ? alpha : 1.0);
}
