// Frames and layouts of other engines' SH (Filament's cmgen and IndirectLight, Unity's ShadeSH9,
// three.js SphericalHarmonics3; Ramamoorthi & Hanrahan 2001) and the reader of cmgen's sh.txt.
#include <penumbra/core/rotation.h>
#include <penumbra/core/sh.h>
#include <penumbra/core/sh_convert.h>
#include <penumbra/core/sh_irradiance.h>
#include <penumbra/core/sh_rotation.h>

#include <glm/mat3x3.hpp>

#include <cassert>
#include <cmath>
#include <cstdlib>

namespace penumbra::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInvPi = 0.31830988618379067154;

// Signed constants K_i with Y_i(n) = K_i·poly_i(n) for Filament's polynomial list
// (1, y, z, x, yx, yz, 3z²−1, zx, x²−y²); the sign is sh.h's Condon–Shortley phase.
constexpr double kBand3Constants[9] = {
    0.28209479177387814347,                                                    // 1/(2√π)
    -0.48860251190291992159, 0.48860251190291992159, -0.48860251190291992159,  // √(3/4π)
    1.0925484305920790705,   -1.0925484305920790705,                           // √(15/4π)
    0.31539156525252000603,                                                    // √(5/16π)
    -1.0925484305920790705,  0.54627421529603953527,                           // √(15/16π)
};

// A quarter turn about +Y written out (rotationAboutY's matrix, without its cos 90° ≈ 6e-17):
// sign +1 turns +Z towards +X.
glm::dmat3 quarterTurnY(double sign) {
  return glm::dmat3(glm::dvec3(0, 0, -sign), glm::dvec3(0, 1, 0), glm::dvec3(sign, 0, 0));
}

glm::dmat3 mirrorX() {
  glm::dmat3 m(1.0);
  m[0][0] = -1.0;
  return m;
}

std::vector<glm::dvec3> first9(const std::vector<glm::dvec3>& c) {
  return std::vector<glm::dvec3>(c.begin(), c.begin() + 9);
}

}  // namespace

const char* mapReadingName(MapReading r) {
  switch (r) {
    case MapReading::kEquirectThreeJs:
      return "equirect-threejs";
    case MapReading::kEquirectOpenExrLatLong:
      return "equirect-latlong";
    case MapReading::kCube:
      return "cube";
    case MapReading::kOther:
      break;
  }
  return "other";
}

glm::dmat3 cmgenPlacement(MapReading r) {
  switch (r) {
    case MapReading::kEquirectThreeJs:
      // cmgen reads column u at atan2(x, z) = 2π(u − ½) and then mirrors x: centre along +Z.
      return quarterTurnY(-1.0);
    case MapReading::kCube:
      return mirrorX();
    case MapReading::kEquirectOpenExrLatLong:
    case MapReading::kOther:
      break;
  }
  return glm::dmat3(1.0);
}

glm::dmat3 threeJsPlacement(MapReading r) {
  switch (r) {
    case MapReading::kEquirectOpenExrLatLong:
      return quarterTurnY(1.0);
    case MapReading::kCube:
      return mirrorX();
    case MapReading::kEquirectThreeJs:
    case MapReading::kOther:
      break;
  }
  return glm::dmat3(1.0);
}

glm::dmat3 unityFromGltf() { return mirrorX(); }

std::vector<glm::dvec3> transformSh(int order, const std::vector<glm::dvec3>& coeffs,
                                    const glm::dmat3& Q) {
  assert(coeffs.size() == std::size_t(shCount(order)) &&
         "transformSh(): coeffs must hold order² values");
  std::vector<glm::dvec3> out(coeffs);
  glm::dmat3 R = Q;
  if (glm::determinant(Q) < 0) {
    // Q = (−I)·R: f(−ω) has coefficients (−1)^l f_lm, then R rotates.
    R = -Q;
    for (std::size_t i = 0; i < out.size(); ++i)
      if (shBand(int(i)) & 1) out[i] = -out[i];
  }
  assert(isProperRotation(R) && "transformSh(): Q must be orthogonal");
  const ShRotation rot(order, R);
  for (int c = 0; c < 3; ++c) rot.apply(&out[0][c], &out[0][c], 3);
  return out;
}

std::vector<glm::dvec3> toRamamoorthiHanrahan(const std::vector<glm::dvec3>& coeffs) {
  std::vector<glm::dvec3> out(coeffs);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int l = shBand(static_cast<int>(i));
    const int m = static_cast<int>(i) - l * (l + 1);
    if (m & 1) out[i] = -out[i];  // & 1 is also true for odd negative m
  }
  return out;
}

std::array<glm::dvec3, 9> toFilamentIrradiance(const std::vector<glm::dvec3>& irradiance,
                                               MapReading reading) {
  assert(irradiance.size() >= 9 && "toFilamentIrradiance(): order-3 input (9 entries) required");
  const std::vector<glm::dvec3> e = transformSh(3, first9(irradiance), cmgenPlacement(reading));
  std::array<glm::dvec3, 9> f;
  for (int i = 0; i < 9; ++i) f[i] = e[i] * (kBand3Constants[i] * kInvPi);
  return f;
}

UnityShConstants toUnity(const std::vector<glm::dvec3>& irradiance) {
  assert(irradiance.size() >= 9 && "toUnity(): order-3 input (9 entries) required");
  // The irradiance in Unity's frame, then the polynomial of Filament's layout (Σ f_i poly_i(n) =
  // E(n)/π) regrouped the way ShadeSH9 multiplies it: 3z²−1 splits into 3·zz (SHB.z) and −1
  // (SHA.w).
  const std::vector<glm::dvec3> e = transformSh(3, first9(irradiance), unityFromGltf());
  std::array<glm::dvec3, 9> f;
  for (int i = 0; i < 9; ++i) f[i] = e[i] * (kBand3Constants[i] * kInvPi);
  UnityShConstants u;
  glm::dvec4* a[3] = {&u.shAr, &u.shAg, &u.shAb};
  glm::dvec4* b[3] = {&u.shBr, &u.shBg, &u.shBb};
  for (int c = 0; c < 3; ++c) {
    *a[c] = glm::dvec4(f[3][c], f[1][c], f[2][c], f[0][c] - f[6][c]);
    *b[c] = glm::dvec4(f[4][c], f[5][c], 3.0 * f[6][c], f[7][c]);
  }
  u.shC = glm::dvec4(f[8].x, f[8].y, f[8].z, 1.0);
  return u;
}

std::array<glm::dvec3, 9> toThreeJs(const std::vector<glm::dvec3>& radiance, MapReading reading) {
  assert(radiance.size() >= 9 && "toThreeJs(): order-3 input (9 entries) required");
  const std::vector<glm::dvec3> l =
      toRamamoorthiHanrahan(transformSh(3, first9(radiance), threeJsPlacement(reading)));
  std::array<glm::dvec3, 9> out;
  for (int i = 0; i < 9; ++i) out[i] = l[i];
  return out;
}

Expected<CmgenSh> parseCmgenSh(const std::string& text, const std::string& name) {
  CmgenSh sh;
  bool kindKnown = false;
  int lineNo = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = name + ": line " + std::to_string(lineNo) + ": ";
    const std::size_t open = line.find('('), close = line.find(')');
    const std::size_t comment = line.find("//");
    if (open == std::string::npos || close == std::string::npos || comment == std::string::npos ||
        !(open < close && close < comment))
      return Status::invalid(where + "expected '(r, g, b); // Llm' as cmgen writes it");
    glm::dvec3 v;
    const char* p = line.c_str() + open + 1;
    for (int c = 0; c < 3; ++c) {
      char* after = nullptr;
      v[c] = std::strtod(p, &after);
      if (after == p) return Status::invalid(where + "expected three numbers in '( )'");
      p = after;
      while (*p == ' ' || *p == '\t') ++p;
      if (c < 2 && *p++ != ',') return Status::invalid(where + "expected three numbers in '( )'");
    }
    if (p != line.c_str() + close)
      return Status::invalid(where + "expected three numbers in '( )'");
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      return Status::invalid(where + "non-finite coefficient");
    // The label must name the next coefficient: cmgen writes l, m in order.
    const int i = int(sh.values.size());
    const int l = shBand(i), m = i - l * (l + 1);
    std::string label = line.substr(comment + 2);
    label.erase(0, label.find_first_not_of(" \t"));
    label.erase(label.find_last_not_of(" \t") + 1);
    const std::string expected = "L" + std::to_string(l) + std::to_string(m);
    if (label.compare(0, expected.size(), expected) != 0 ||
        (label.size() > expected.size() && label[expected.size()] != ','))
      return Status::invalid(where + "label '" + label + "' where cmgen writes '" + expected +
                             "' (coefficients in l, m order)");
    const std::string rest = label.substr(expected.size());
    CmgenSh::Kind kind;
    if (rest.empty())
      kind = CmgenSh::Kind::kRadiance;
    else if (rest == ", irradiance")
      kind = CmgenSh::Kind::kIrradiance;
    else if (rest == ", irradiance, pre-scaled base")
      kind = CmgenSh::Kind::kPreScaled;
    else
      return Status::invalid(where + "unknown label '" + label + "'");
    if (kindKnown && kind != sh.kind)
      return Status::invalid(where + "label '" + label + "' mixes kinds of coefficients");
    sh.kind = kind;
    kindKnown = true;
    sh.values.push_back(v);
  }
  const int n = int(sh.values.size());
  int order = 0;
  while ((order + 1) * (order + 1) <= n) ++order;
  if (n == 0 || order * order != n || order > kMaxShOrder)
    return Status::invalid(name + ": " + std::to_string(n) +
                           " coefficients; cmgen writes N² lines for N bands, N in 1..8");
  if (sh.kind == CmgenSh::Kind::kPreScaled && order != 3)
    return Status::invalid(name + ": pre-scaled coefficients come in 3 bands (9 lines), not " +
                           std::to_string(order));
  sh.order = order;
  return sh;
}

std::vector<glm::dvec3> cmgenShRadiance(const CmgenSh& sh) {
  std::vector<glm::dvec3> out(sh.values);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int l = shBand(int(i));
    const double a = lambertZonal(l);
    switch (sh.kind) {
      case CmgenSh::Kind::kRadiance:
        break;
      case CmgenSh::Kind::kIrradiance:
        out[i] = a == 0 ? glm::dvec3(0) : out[i] / a;
        break;
      case CmgenSh::Kind::kPreScaled:
        out[i] *= kPi / (kBand3Constants[i] * a);
        break;
    }
  }
  return out;
}

}  // namespace penumbra::core
