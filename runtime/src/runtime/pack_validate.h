// What a 1.2 environment or scene manifest or a 1.3 surface material must satisfy to be stored in a
// pack, as one routine each that the writer runs on its input (bake/pack) and the reader on what it
// decoded (pack_environment.cpp, pack_scene.cpp, pack_material.cpp): a bake can then never write a
// pack the runtime refuses.
// The reader's own checks of the bytes (bounds, counts, reserved bytes) come first; these see
// well-formed values only. Messages name the record ("scene object 'x': ..."), without the pack.
#pragma once

#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/status.h>
#include <penumbra/runtime/pack.h>

namespace penumbra::runtime::pack {

// Name and source non-empty and without NUL bytes, window mode a core::ShWindow, shape one of
// kNone, kHann, kLanczos, width finite and >= 0, minIrradiance finite, a kCube map whose faces hold
// S²·3 floats, then core::validateEnvironmentLighting (orders, sizes, finite values, factors in
// [0, 1], windowed = radiance × factors, totalEnergy >= 0, S a power of two in 1..1024).
core::Status validateEnvironment(const core::EnvironmentLighting& lighting);

// Ids and names non-empty, without NUL bytes and unique per table (units, environments, objects);
// unit kinds valid and files plain names (no '/', '\', not "." or ".."); every unit index in range
// and of its kind (environment → kEnvironment, shUnit → kShadowed or kInterreflected, waveletUnit →
// kWavelet, meshUnit → kMesh), each object with at least one unit and a wavelet unit only on a
// hero; instanceOf empty or another object's name; part ranges non-empty, following each other in
// order and covering every part once; all doubles finite and bakedFromWorld a proper rotation
// (RᵀR = I and det R = 1 within 1e-6).
core::Status validateScene(const SceneManifestView& scene);

// Alpha mode a PackAlphaMode, alpha cutoff finite and >= 0, every baseColorFactor component and the
// transmission in [0, 1] (NaN refused). The message says what is wrong without naming the object
// ("has transmission 1.500000, outside [0, 1]"): callers put "<object>'s material " before it.
core::Status validateMaterial(const PackMaterial& material);

// 1.5: a glossy transfer's values: lobe parameter in range (Phong exponent 0..1e5, GGX α
// 0.02..1), specular in [0, 1], compression error finite and >= 0, weight scales >= 0. The
// structure (orders, counts, sizes, finite arrays) is the reader's and the writer's own check.
core::Status validateGlossy(const GlossyTransferView& glossy);

}  // namespace penumbra::runtime::pack
