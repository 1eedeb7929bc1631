#version 330 core
// Glossy PRT per vertex (Sloan, Kautz & Snyder 2002 §6; clustered PCA: Sloan, Hall, Hart & Snyder
// 2003): the transferred radiance t = M·L, read per vertex (whole matrices, product on the CPU) or
// reconstructed from the vertex's cluster and N weights over the cluster's projected lighting
// P_{c,r} = B_{c,r}·L (computed once per frame), convolved with the zonal BRDF lobe λ_l and
// evaluated at the reflected view direction R in the bake frame:
//   B = diffuse (penumbra/gl/prt_transfer.glsl, when bound) + specular ⊙ Σ_i λ_{l(i)} t_i Y_i(R).
// Y is the basis of penumbra/core/sh.h (real, orthonormal, index l(l+1)+m, Condon–Shortley phase).
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 3) in vec2 aTexcoord;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;
uniform mat3 uNormalMatrix;   // inverse transpose of uModel's upper 3×3
uniform mat3 uBakeFromWorld;  // world directions → the bake frame the transfer lives in
uniform vec3 uEye;            // world position of the eye
uniform int uGlossyOrder;     // n, 2..6
uniform int uGlossyMode;      // 0: t per vertex in uGlossyVertex; 1: clustered PCA
uniform int uGlossyVectors;   // N (mode 1)
uniform float uLobe[8];       // λ_l
uniform vec3 uSpecular;
uniform int uDiffuse;         // 1: add penumbraPrtRadiance
// Mode 0: n² RGBA32F texels per vertex (t_i.rgb). Mode 1: R32F, per vertex its cluster index then
// its N weights.
uniform samplerBuffer uGlossyVertex;
// Mode 1: RGBA32F, texel (c·(N+1) + r)·n² + i holds P_{c,r,i}.rgb.
uniform samplerBuffer uGlossyFrame;

vec3 penumbraPrtRadiance(int vertexId);

out vec3 vRadiance;
out vec2 vTexcoord;

const float kPi = 3.14159265358979;

// Y_0 … Y_{order²−1} at the unit direction d by the associated Legendre recurrences, with
// s^m cos mφ and s^m sin mφ taken as Re and Im of (x + iy)^m (no division by sin θ).
void shEvaluate(vec3 d, int order, out float y[36]) {
  for (int i = 0; i < 36; ++i) y[i] = 0.0;
  float cm = 1.0, sm = 0.0, pmm = 1.0;
  for (int m = 0; m < order; ++m) {
    if (m > 0) {
      float c = cm * d.x - sm * d.y;
      sm = cm * d.y + sm * d.x;
      cm = c;
      pmm *= -(2.0 * float(m) - 1.0);
    }
    float prev2 = 0.0, prev1 = 0.0;
    for (int l = m; l < order; ++l) {
      float p;
      if (l == m)
        p = pmm;
      else if (l == m + 1)
        p = d.z * float(2 * m + 1) * pmm;
      else
        p = (float(2 * l - 1) * d.z * prev1 - float(l + m - 1) * prev2) / float(l - m);
      prev2 = prev1;
      prev1 = p;
      float ratio = 1.0;  // (l − m)! / (l + m)!
      for (int t = l - m + 1; t <= l + m; ++t) ratio /= float(t);
      float k = sqrt(float(2 * l + 1) / (4.0 * kPi) * ratio);
      int centre = l * l + l;
      if (m == 0) {
        y[centre] = k * p;
      } else {
        y[centre + m] = sqrt(2.0) * k * p * cm;
        y[centre - m] = sqrt(2.0) * k * p * sm;
      }
    }
  }
}

void main() {
  vTexcoord = aTexcoord;
  vec4 world = uModel * vec4(aPosition, 1.0);
  vec3 n = normalize(uNormalMatrix * aNormal);
  vec3 v = normalize(uEye - world.xyz);
  vec3 r = normalize(uBakeFromWorld * reflect(-v, n));
  int n2 = uGlossyOrder * uGlossyOrder;
  vec3 t[36];
  if (uGlossyMode == 0) {
    for (int i = 0; i < n2; ++i) t[i] = texelFetch(uGlossyVertex, gl_VertexID * n2 + i).rgb;
  } else {
    int stride = uGlossyVectors + 1;
    int cluster = int(texelFetch(uGlossyVertex, gl_VertexID * stride).x + 0.5);
    int base = cluster * stride * n2;
    for (int i = 0; i < n2; ++i) t[i] = texelFetch(uGlossyFrame, base + i).rgb;
    for (int k = 0; k < uGlossyVectors; ++k) {
      float w = texelFetch(uGlossyVertex, gl_VertexID * stride + 1 + k).x;
      int row = base + (k + 1) * n2;
      for (int i = 0; i < n2; ++i) t[i] += w * texelFetch(uGlossyFrame, row + i).rgb;
    }
  }
  float y[36];
  shEvaluate(r, uGlossyOrder, y);
  vec3 b = vec3(0.0);
  for (int l = 0; l < uGlossyOrder; ++l)
    for (int i = l * l; i < (l + 1) * (l + 1); ++i) b += uLobe[l] * y[i] * t[i];
  vec3 radiance = uSpecular * b;
  if (uDiffuse == 1) radiance += penumbraPrtRadiance(gl_VertexID);
  vRadiance = radiance;
  gl_Position = uProjection * uView * world;
}
