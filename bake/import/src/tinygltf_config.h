// Includes tiny_gltf.h with the configuration penumbra_import builds it with (Draco on, no image
// writing). Include this, never <tiny_gltf.h> directly, so declarations match the implementation.
#pragma once

#ifndef TINYGLTF_ENABLE_DRACO
#define TINYGLTF_ENABLE_DRACO
#endif
#ifndef TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#endif
#include <tiny_gltf.h>
