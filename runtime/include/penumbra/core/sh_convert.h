// Converters from Penumbra's SH (sh.h basis, Condon–Shortley phase, glTF world frame) to what other
// engines read, and back from what Filament's cmgen writes. docs/CONVENTIONS.md ("Exports to other
// engines") derives every matrix and constant below from the engines' sources; tests/unit/
// sh_convert_test.cpp checks the published shader formulas and tests/cli/export_*_test.cpp the
// engines' own tools (cmgen, three.js).
//
// Two separate things change between engines, and each function says which it does:
//  - the *frame*: where a direction lies. Filament and three.js use glTF's frame (right-handed,
//    +Y up); Unity is left-handed (+Y up): a glTF asset comes into Unity with x negated. And each
//    engine's own tool *places a map file* differently: the texel Penumbra sees at world direction
//    d (core/environment.h), cmgen and three.js show at Q·d (MapReading, cmgenPlacement,
//    threeJsPlacement below);
//  - the *layout*: which quantity (radiance L or irradiance E, with or without 1/π), which basis
//    signs, which constants are folded in.
// Inputs are *irradiance* coefficients E_lm (sh_irradiance.h: E(n) = Σ E_lm Y_lm(n), no 1/π) unless
// a function says radiance.
#pragma once

#include <penumbra/core/status.h>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <string>
#include <vector>

namespace penumbra::core {

// ---- Frames -------------------------------------------------------------------------------------

// How Penumbra read the map a set of coefficients came from (core/environment.h).
enum class MapReading {
  kEquirectThreeJs,         // equirect, three.js mapping: centre column along +X
  kEquirectOpenExrLatLong,  // equirect, OpenEXR envmap=latlong: centre column along +Z
  kCube,                    // six OpenGL faces as they are (face files, crosses, OpenEXR cube)
  kOther,                   // read by Penumbra alone (an angular probe): no engine tool reads it
};
const char* mapReadingName(
    MapReading r);  // "equirect-threejs", "equirect-latlong", "cube", "other"

// Where cmgen (Filament 1.9, default options: mirrored) puts a map's texels: the texel Penumbra
// sees at d, cmgen's output shows in Filament's world at Q·d.
//   kEquirectThreeJs:        Q = rotationAboutY(−90°) (a quarter turn: +X → +Z, +Z → −X)
//   kEquirectOpenExrLatLong: Q = I
//   kCube:                   Q = diag(−1, 1, 1) (cmgen mirrors cube maps; --no-mirror would not)
//   kOther:                  Q = I (cmgen reads no angular probe; Penumbra's placement is kept)
glm::dmat3 cmgenPlacement(MapReading r);

// Where three.js (r187) puts a map's texels: EquirectangularReflectionMapping for equirect files,
// a CubeTexture of the six faces (sampled with x negated, `flipEnvMap`) for cubes.
//   kEquirectThreeJs: Q = I;  kEquirectOpenExrLatLong: Q = rotationAboutY(+90°) (EXRLoader ignores
//   the envmap attribute);  kCube: Q = diag(−1, 1, 1);  kOther: Q = I
glm::dmat3 threeJsPlacement(MapReading r);

// Unity's world from glTF's: x negated, y and z kept (what glTF importers for Unity apply to every
// position, normal and direction). diag(−1, 1, 1).
glm::dmat3 unityFromGltf();

// The coefficients of g(ω) = f(Qᵀω) — f carried along by Q, a light at d moves to Q·d — for any
// orthogonal Q: a rotation (sh_rotation.h), or a reflection (Q = −R: the point reflection −I
// multiplies band l by (−1)^l, then R rotates). `coeffs` holds order² RGB values.
std::vector<glm::dvec3> transformSh(int order, const std::vector<glm::dvec3>& coeffs,
                                    const glm::dmat3& Q);

// ---- Layouts ------------------------------------------------------------------------------------

// Ramamoorthi–Hanrahan 2001 / OpenGL Shading Language book convention: the same magnitudes with
// every odd-m coefficient negated (their basis omits the Condon–Shortley phase). Works on any
// coefficient set of order² entries (radiance or irradiance). In that convention RH01's
// quadratic form E(n) = c1 L22 (x²−y²) + c3 L20 z² + c4 L00 − c5 L20
//   + 2c1 (L2−2 xy + L21 xz + L2−1 yz) + 2c2 (L11 x + L1−1 y + L10 z)
// (c1 = 0.429043, c2 = 0.511664, c3 = 0.743125, c4 = 0.886227, c5 = 0.247708) applies to the
// *radiance* coefficients converted by this function. Frame unchanged.
std::vector<glm::dvec3> toRamamoorthiHanrahan(const std::vector<glm::dvec3>& coeffs);

// Filament's pre-scaled irradiance (IndirectLight::Builder::irradiance(3, sh); what `cmgen --sh=3
// --sh-shader` writes): 9 RGB values f_i = E'_i · K_i / π, where E' = transformSh(E, cmgenPlacement
// (reading)) is the irradiance in Filament's world as cmgen places the same map, and K_i is the
// signed constant of Y_i without its polynomial (0.282095, −0.488603, 0.488603, −0.488603,
// 1.092548, −1.092548, 0.315392, −1.092548, 0.546274). Filament's shader evaluates
// Σ f_i·poly_i(n), poly = (1, y, z, x, yx, yz, 3z²−1, zx, x²−y²), and gets E'(n)/π: diffuse =
// albedo × that. Order-3 input (9 entries) required.
std::array<glm::dvec3, 9> toFilamentIrradiance(const std::vector<glm::dvec3>& irradiance,
                                               MapReading reading);

// Unity's ShadeSH9 constants (unity_SHAr, SHAg, SHAb, SHBr, SHBg, SHBb, SHC) in *Unity's frame*
// (unityFromGltf: the scene a glTF importer brings into Unity), from 9 irradiance coefficients in
// Penumbra's. Unity's SH include the 1/π: for a Unity direction n_U = (−n.x, n.y, n.z),
// ShadeSH9(n_U) = E(n)/π, with
//   x1 = dot(SHA, (n_U, 1)), x2 = dot(SHB, n_U.xyzz * n_U.yzzx), x3 = SHC.rgb · (n_U.x² − n_U.y²).
// SHC.w is 1 (unused by ShadeSH9), as Unity's GetShaderConstantsFromNormalizedSH writes it.
struct UnityShConstants {
  glm::dvec4 shAr, shAg, shAb, shBr, shBg, shBb, shC;
};
UnityShConstants toUnity(const std::vector<glm::dvec3>& irradiance);

// three.js SphericalHarmonics3 coefficients (LightProbe.sh; SphericalHarmonics3.fromArray takes
// them flattened r, g, b per coefficient) from 9 *radiance* coefficients L in Penumbra's frame:
// the radiance in three.js's world as three.js places the same map (threeJsPlacement(reading)),
// in three.js's basis, which omits the Condon–Shortley phase (getBasisAt: 0.282095, 0.488603·y,
// 0.488603·z, 0.488603·x, 1.092548·xy, 1.092548·yz, 0.315392·(3z²−1), 1.092548·xz,
// 0.546274·(x²−y²)), so odd-m coefficients are negated. Radiance: no π, no cosine;
// getIrradianceAt(n) gives E(n) (no 1/π) and three.js's shader multiplies it by albedo/π.
std::array<glm::dvec3, 9> toThreeJs(const std::vector<glm::dvec3>& radiance, MapReading reading);

// ---- Reading cmgen's sh.txt ---------------------------------------------------------------------

// What a cmgen SH text file holds, from each line's label ("L00", "L00, irradiance",
// "L00, irradiance, pre-scaled base"):
//   kRadiance  (cmgen --sh=N --sh-output=F.txt):            L_lm, N bands
//   kIrradiance (… --sh-irradiance):                         E_lm = A_l·L_lm (no 1/π), N bands
//   kPreScaled (… --sh-shader, and `cmgen --deploy`'s sh.txt): f_i = E_i·K_i/π, 3 bands
// Coefficients are in Filament's world, which is glTF's frame and so Penumbra's: no placement is
// applied when reading (placements concern map files, not lighting).
struct CmgenSh {
  enum class Kind { kRadiance, kIrradiance, kPreScaled };
  Kind kind = Kind::kRadiance;
  int order = 0;                   // bands
  std::vector<glm::dvec3> values;  // order² RGB, as written
};

// Parses cmgen's text: one line per coefficient in l, m order, "(r, g, b); // L<l><m>[, irradiance]
// [, pre-scaled base]", blank lines ignored. Invalid input (naming `name` and the line) for
// anything else: a missing or misplaced label, labels that disagree in kind, a count that is not
// a square of 1..kMaxShOrder (9 for pre-scaled), or non-finite numbers.
Expected<CmgenSh> parseCmgenSh(const std::string& text, const std::string& name);

// The radiance L_lm (Penumbra's basis and frame) of parsed cmgen coefficients: L = E/A_l for
// irradiance (zero where A_l = 0: odd l ≥ 3, which irradiance cannot tell), L_i = f_i·π/(K_i·A_l)
// for pre-scaled values.
std::vector<glm::dvec3> cmgenShRadiance(const CmgenSh& sh);

}  // namespace penumbra::core
