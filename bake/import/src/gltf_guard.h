// Internal: what a glTF file may not do to the importer (hostile input), kept apart from the
// importer proper: nest JSON deep enough to overflow tinygltf's recursive value parser, make
// tinygltf read devices, FIFOs or files outside the confinement root, decode images larger than a
// bake can hold, turn the node hierarchy into a DAG that expands exponentially, or place a mesh
// with a transform that collapses or overflows it.
#pragma once

#include <penumbra/core/status.h>

#include "tinygltf_config.h"

#include <glm/mat4x4.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace penumbra::bake::detail {

// tinygltf parses `extras` and `extensions` recursively; 30 000 nested arrays overflowed the stack.
// glTF's own structure is about 8 levels deep.
constexpr int kMaxGltfJsonDepth = 256;
// Expanded scene size: node × primitive instances, and their vertices before preparation.
constexpr std::size_t kMaxGltfInstances = 100000;
constexpr std::size_t kMaxGltfInstancedVertices = std::size_t(1) << 24;
// Decoded base-colour images (stb_image would allocate what the PNG header declares).
constexpr long long kMaxGltfImagePixels = 1LL << 26;

// Status::invalid when JSON arrays/objects nest deeper than kMaxGltfJsonDepth (strings skipped).
core::Status checkJsonDepth(const std::string& path, const std::string& json);

// %XX decoding of a URI reference, as tinygltf applies it before opening the file.
std::string decodeUriPercent(const std::string& uri);

// Points `loader` at file callbacks that read through bake/io's input_file.h (regular files only,
// capped by their size, inside the confinement root) and never outside `baseDir` by tinygltf's
// fallback to the current directory; and at an image loader that refuses images of more than
// kMaxGltfImagePixels before decoding them. `baseDir` must outlive the loader's use.
void guardLoader(tinygltf::TinyGLTF& loader, const std::string* baseDir);

// The node hierarchy from `roots` must be a forest (glTF 2.0 §3.5.2: no cycles, at most one
// parent): a node reached twice — a child of two nodes, or listed twice — is Status::invalid
// (40 levels of a node listed twice expanded to 2^40 instances). Also caps the expanded instances
// and their vertices (kMaxGltf*) with a message saying so. Runs without recursion.
core::Status checkNodeForest(const std::string& path, const tinygltf::Model& model,
                             const std::vector<int>& roots);

// Status::invalid when the world transform of node `node` placing a mesh is not finite, singular
// (scale 0, an all-zero matrix) or scales by less than 1e-30 or more than 1e30 along an axis
// (float positions would collapse to zero or overflow: silent all-zero transfer before).
core::Status checkMeshTransform(const std::string& path, int node, const glm::dmat4& world);

}  // namespace penumbra::bake::detail
