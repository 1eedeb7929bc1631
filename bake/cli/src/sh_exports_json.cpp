// SH lighting JSON blocks shared by the irradiance and inverse-lighting commands.
#include "sh_exports_json.h"

#include "cli_common.h"

#include <glm/mat3x3.hpp>

#include <array>
#include <string>

namespace penumbra::cli {
namespace {

// Row-major rows of Q (d_engine = Q·d_penumbra).
nlohmann::json matrixRows(const glm::dmat3& q) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({q[0][r], q[1][r], q[2][r]});
  return rows;
}

nlohmann::json rgb9(const std::array<glm::dvec3, 9>& v) {
  return rgbArray(std::vector<glm::dvec3>(v.begin(), v.end()));
}

}  // namespace

nlohmann::json shConventionJson() {
  nlohmann::json c;
  c["basis"] =
      "real orthonormal spherical harmonics, index l(l+1)+m, Condon-Shortley phase "
      "(Y1,-1 = -sqrt(3/4pi) y, Y1,0 = sqrt(3/4pi) z, Y1,1 = -sqrt(3/4pi) x)";
  c["frame"] = "glTF world: right-handed, +Y up";
  c["radiance_sh"] = "coefficients L_lm of the linear radiance";
  c["irradiance_sh"] =
      "E_lm = w_l * A_l * L_lm: E(n) = sum E_lm Y_lm(n) = integral of L(w) max(n.w,0) dw, "
      "no 1/pi; diffuse exit radiance B = albedo/pi * E";
  return c;
}

// Every export labelled with its engine's API, quantity and frame (docs/CONVENTIONS.md, "Exports
// to other engines"). `plain`: no window and no rotation, so cmgen's own output is comparable.
nlohmann::json exportsJson(core::MapReading reading, const std::vector<glm::dvec3>& radiance,
                           const std::vector<glm::dvec3>& irradiance, bool unwindowed,
                           double rotateYDeg, const char* unplacedReason) {
  const bool readable = reading != core::MapReading::kOther;
  nlohmann::json e;
  e["map_reading"] = core::mapReadingName(reading);
  e["ramamoorthi_hanrahan_radiance_sh"] = {
      {"quantity",
       "radiance L_lm (no pi) in the basis without the Condon-Shortley phase (Ramamoorthi & "
       "Hanrahan 2001, OpenGL Shading Language): odd-m coefficients negated"},
      {"frame", "Penumbra world (glTF: right-handed, +Y up)"},
      {"values", rgbArray(core::toRamamoorthiHanrahan({radiance.begin(), radiance.begin() + 9}))}};

  nlohmann::json f = {
      {"api", "filament::IndirectLight::Builder::irradiance(3, sh)"},
      {"quantity",
       "pre-scaled irradiance f_i = E_i * K_i / pi (basis constants and the Lambertian 1/pi "
       "folded in): Filament's shader sums f_i * poly_i(n), poly = (1, y, z, x, yx, yz, "
       "3z^2-1, zx, x^2-y^2), and multiplies by the albedo"},
      {"frame", readable
                    ? "Filament world (right-handed, +Y up) as cmgen places this map: "
                      "d_filament = placement * d_penumbra"
                    : std::string("Penumbra world (") + unplacedReason + "): placement identity"},
      {"placement", matrixRows(core::cmgenPlacement(reading))},
      {"values", rgb9(core::toFilamentIrradiance(irradiance, reading))}};
  if (readable && unwindowed && rotateYDeg == 0)
    f["cmgen_equivalent"] =
        std::string("cmgen --sh=3 --sh-shader --sh-window=no --sh-output=sh.txt MAP") +
        (reading == core::MapReading::kCube ? " (the six faces as a horizontal cross)" : "");
  e["filament_irradiance_sh"] = f;

  const core::UnityShConstants u = core::toUnity(irradiance);
  auto v4 = [](const glm::dvec4& v) { return nlohmann::json{v.x, v.y, v.z, v.w}; };
  e["unity"] = {
      {"api", "unity_SHAr, SHAg, SHAb, SHBr, SHBg, SHBb, SHC (ShadeSH9, UnityCG.cginc)"},
      {"quantity", "ShadeSH9(n_unity) = E(n)/pi (irradiance over pi, Unity's SH convention)"},
      {"frame",
       "Unity world (left-handed, +Y up): n_unity = (-x, y, z) of the glTF direction, the x "
       "mirror glTF importers for Unity apply"},
      {"placement", matrixRows(core::unityFromGltf())},
      {"SHAr", v4(u.shAr)},
      {"SHAg", v4(u.shAg)},
      {"SHAb", v4(u.shAb)},
      {"SHBr", v4(u.shBr)},
      {"SHBg", v4(u.shBg)},
      {"SHBb", v4(u.shBb)},
      {"SHC", v4(u.shC)}};

  e["threejs_light_probe"] = {
      {"api",
       "new THREE.LightProbe(new THREE.SphericalHarmonics3().fromArray(values.flat())) (r187)"},
      {"quantity",
       "radiance L_lm (no pi) in three.js's basis (SphericalHarmonics3.getBasisAt: no "
       "Condon-Shortley phase); getIrradianceAt(n) = E(n), no 1/pi"},
      {"frame", readable
                    ? "three.js world (right-handed, +Y up) as three.js places this map "
                      "(equirect: EquirectangularReflectionMapping; cube: a CubeTexture of "
                      "the faces): d_three = placement * d_penumbra"
                    : std::string("Penumbra world (") + unplacedReason + "): placement identity"},
      {"placement", matrixRows(core::threeJsPlacement(reading))},
      {"values", rgb9(core::toThreeJs(radiance, reading))}};
  return e;
}

}  // namespace penumbra::cli
