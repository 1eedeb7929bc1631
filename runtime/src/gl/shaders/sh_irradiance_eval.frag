#version 330 core
// Irradiance E(n) from RGB SH irradiance coefficients E_lm (penumbra/core/sh_irradiance.h:
// E_lm = w_l·A_l·L_lm, no 1/π folded in), real orthonormal basis with the Condon–Shortley phase
// (penumbra/core/sh.h), bands l <= 4. A function library without main(): the program wrapper
// compiles it into the vertex stage (per-vertex shading) or the fragment stage (per-fragment), so
// it uses nothing stage-specific. The polynomials are the closed forms of core::shEvaluate (float).

uniform int uShOrder;               // 1..5 bands
uniform vec3 uShIrradiance[25];     // E_lm at index l(l+1)+m, RGB; entries past order² unused
uniform mat3 uEnvRotation;          // R: the environment is rotated by R, so E is read at Rᵀn

vec3 penumbraIrradiance(vec3 worldNormal) {
  vec3 n = transpose(uEnvRotation) * worldNormal;
  float x = n.x, y = n.y, z = n.z;
  vec3 e = 0.28209479177387814 * uShIrradiance[0];
  if (uShOrder > 1) {
    e += -0.48860251190291992 * y * uShIrradiance[1];
    e += 0.48860251190291992 * z * uShIrradiance[2];
    e += -0.48860251190291992 * x * uShIrradiance[3];
  }
  if (uShOrder > 2) {
    float x2 = x * x, y2 = y * y, z2 = z * z;
    e += 1.0925484305920792 * x * y * uShIrradiance[4];
    e += -1.0925484305920792 * y * z * uShIrradiance[5];
    e += 0.31539156525252005 * (3.0 * z2 - 1.0) * uShIrradiance[6];
    e += -1.0925484305920792 * x * z * uShIrradiance[7];
    e += 0.54627421529603959 * (x2 - y2) * uShIrradiance[8];
    if (uShOrder > 3) {
      e += -0.59004358992664352 * y * (3.0 * x2 - y2) * uShIrradiance[9];
      e += 2.8906114426405538 * x * y * z * uShIrradiance[10];
      e += -0.45704579946446572 * y * (5.0 * z2 - 1.0) * uShIrradiance[11];
      e += 0.37317633259011540 * z * (5.0 * z2 - 3.0) * uShIrradiance[12];
      e += -0.45704579946446572 * x * (5.0 * z2 - 1.0) * uShIrradiance[13];
      e += 1.4453057213202769 * z * (x2 - y2) * uShIrradiance[14];
      e += -0.59004358992664352 * x * (x2 - 3.0 * y2) * uShIrradiance[15];
    }
    if (uShOrder > 4) {
      e += 2.5033429417967046 * x * y * (x2 - y2) * uShIrradiance[16];
      e += -1.7701307697799304 * y * z * (3.0 * x2 - y2) * uShIrradiance[17];
      e += 0.94617469575756008 * x * y * (7.0 * z2 - 1.0) * uShIrradiance[18];
      e += -0.66904654355728921 * y * z * (7.0 * z2 - 3.0) * uShIrradiance[19];
      e += 0.10578554691520431 * (35.0 * z2 * z2 - 30.0 * z2 + 3.0) * uShIrradiance[20];
      e += -0.66904654355728921 * x * z * (7.0 * z2 - 3.0) * uShIrradiance[21];
      e += 0.47308734787878004 * (x2 - y2) * (7.0 * z2 - 1.0) * uShIrradiance[22];
      e += -1.7701307697799304 * x * z * (x2 - 3.0 * y2) * uShIrradiance[23];
      e += 0.62583573544917614 * (x2 * x2 - 6.0 * x2 * y2 + y2 * y2) * uShIrradiance[24];
    }
  }
  return e;
}
