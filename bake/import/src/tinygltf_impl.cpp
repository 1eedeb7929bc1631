// The one translation unit holding tinygltf's implementation (Debian's header, 2.7.0), built with
// TINYGLTF_ENABLE_DRACO (KHR_draco_mesh_compression) because Debian's libtinygltf.so lacks it.
// The defines come from CMakeLists.txt so every user of tiny_gltf.h sees the same configuration
// through tinygltf_config.h. stb_image's implementation lives in penumbra_stb_impl.
#include "tinygltf_config.h"
