#version 330 core
// The environment itself behind the scene: radiance L(Rᵀd) along each pixel's world view ray d,
// in the mappings of penumbra/core/environment.h (equirect three.js, OpenEXR lat-long, cube).
in vec2 vNdc;

uniform mat4 uRayFromNdc;   // inverse(projection · view without translation)
uniform mat3 uEnvRotation;  // R: the environment is rotated by R (radiance seen along d is L(Rᵀd))
uniform int uMapping;       // 0 equirect three.js, 1 equirect OpenEXR lat-long, 2 cube
uniform vec2 uEquirectSize; // W, H in texels
uniform float uScale;       // radiance multiplier
uniform sampler2D uEquirect;
uniform samplerCube uCube;

layout(location = 0) out vec4 fColor;

const float kPi = 3.14159265358979324;

void main() {
  vec4 h = uRayFromNdc * vec4(vNdc, 1.0, 1.0);
  vec3 d = normalize(transpose(uEnvRotation) * (h.xyz / h.w));
  vec3 radiance;
  if (uMapping == 2) {
    radiance = texture(uCube, d).rgb;
  } else if (uMapping == 1) {
    // Imf::LatLongMap: sample centres at integer pixel positions, x = (−lon/2π + 0.5)(W−1).
    float lat = asin(clamp(d.y, -1.0, 1.0));
    float lon = atan(d.x, d.z);
    vec2 px = vec2((-lon / (2.0 * kPi) + 0.5) * (uEquirectSize.x - 1.0),
                   (-lat / kPi + 0.5) * (uEquirectSize.y - 1.0));
    radiance = texture(uEquirect, (px + 0.5) / uEquirectSize).rgb;
  } else {
    // three.js: u = a/2π + 0.5 with a = atan2(z, x); row 0 (texture t = 0) is the top, +Y.
    float a = atan(d.z, d.x);
    float e = asin(clamp(d.y, -1.0, 1.0));
    radiance = texture(uEquirect, vec2(a / (2.0 * kPi) + 0.5, 0.5 - e / kPi)).rgb;
  }
  fColor = vec4(uScale * radiance, 1.0);
}
