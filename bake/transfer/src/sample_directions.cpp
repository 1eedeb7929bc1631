// Spherical Fibonacci directions (Swinbank & Purser 2006), SplitMix64-style counter hashing
// (Steele, Lea & Flood 2014) and uniform random rotations (Shoemake, Graphics Gems III, 1992).
#include <penumbra/bake/sample_directions.h>

#include <cassert>
#include <cmath>

namespace penumbra::bake {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t splitMix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<glm::dvec3> sphericalFibonacci(int count) {
  assert(count >= 1 && "sphericalFibonacci(): count must be >= 1");
  constexpr double kInvGolden = 0.61803398874989484820;  // 1/φ = φ − 1
  std::vector<glm::dvec3> out(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    // frac() before scaling keeps the angle exact for large k.
    double f = k * kInvGolden;
    f -= std::floor(f);
    const double phi = 2.0 * kPi * f;
    out[static_cast<std::size_t>(k)] = {r * std::cos(phi), r * std::sin(phi), z};
  }
  return out;
}

std::uint64_t hashKey(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t counter) {
  // Chained rather than xor-combined so (a, b) and (b, a) give unrelated streams.
  std::uint64_t h = splitMix(seed);
  h = splitMix(h ^ a);
  h = splitMix(h ^ b);
  return splitMix(h ^ counter);
}

double uniformFromKey(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t counter) {
  return static_cast<double>(hashKey(seed, a, b, counter) >> 11) * 0x1.0p-53;
}

glm::dmat3 vertexRotation(std::uint64_t seed, std::uint32_t object, std::uint32_t vertex) {
  const double u1 = uniformFromKey(seed, object, vertex, 0);
  const double u2 = uniformFromKey(seed, object, vertex, 1);
  const double u3 = uniformFromKey(seed, object, vertex, 2);
  const double s1 = std::sqrt(1.0 - u1), s2 = std::sqrt(u1);
  const double x = s1 * std::sin(2.0 * kPi * u2), y = s1 * std::cos(2.0 * kPi * u2);
  const double z = s2 * std::sin(2.0 * kPi * u3), w = s2 * std::cos(2.0 * kPi * u3);
  // Unit quaternion → rotation matrix (GLM is column-major: m[col][row]).
  glm::dmat3 m;
  m[0][0] = 1 - 2 * (y * y + z * z);
  m[0][1] = 2 * (x * y + w * z);
  m[0][2] = 2 * (x * z - w * y);
  m[1][0] = 2 * (x * y - w * z);
  m[1][1] = 1 - 2 * (x * x + z * z);
  m[1][2] = 2 * (y * z + w * x);
  m[2][0] = 2 * (x * z + w * y);
  m[2][1] = 2 * (y * z - w * x);
  m[2][2] = 1 - 2 * (x * x + y * y);
  return m;
}

}  // namespace penumbra::bake
