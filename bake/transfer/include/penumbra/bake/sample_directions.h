// Direction sets for per-vertex Monte Carlo transfer: a spherical Fibonacci set, randomly rotated
// per vertex by a counter-based RNG so every vertex's sample pattern depends only on
// (seed, object, vertex), never on which thread ran it.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace penumbra::bake {

// `count` (>= 1) unit directions of the spherical Fibonacci lattice (Swinbank & Purser 2006):
// z_k = 1 − (2k+1)/count, φ_k = 2π·frac(k/golden ratio). Each point stands for an equal share
// 4π/count of the sphere, which is the Monte Carlo weight the bake uses.
std::vector<glm::dvec3> sphericalFibonacci(int count);

// Counter-based generator: a 64-bit hash (SplitMix64 finaliser chain) of the key
// (seed, a, b, counter). Same key, same bits, on any thread.
std::uint64_t hashKey(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t counter);
// Uniform double in [0, 1) from hashKey's top 53 bits.
double uniformFromKey(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t counter);

// A uniformly distributed rotation (Shoemake's unit quaternion from three uniforms) keyed by
// (seed, object, vertex). Proper orthonormal matrix, det +1.
glm::dmat3 vertexRotation(std::uint64_t seed, std::uint32_t object, std::uint32_t vertex);

}  // namespace penumbra::bake
