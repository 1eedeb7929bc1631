// Writes a few small, valid .pnb packs (PackBuilder) as the pack reader fuzzer's seed corpus: one
// float32 mono object, one float16 RGB object, two objects with metadata, one without transfer, the
// 1.2 chunks: an environment's lighting (order 2, 2×2 cube faces) and a scene manifest, and the 1.3
// chunks: materials with texture coordinates and a 2×2 base-colour image shared by two objects.
#include <penumbra/bake/pack_writer.h>
#include <penumbra/bake/scene_mesh.h>
#include <penumbra/core/environment_lighting.h>

#include <cstdio>
#include <memory>
#include <string>
#include <utility>

namespace {

penumbra::bake::PackObject tetrahedron(const std::string& name, std::uint32_t order,
                                       std::uint32_t channels,
                                       penumbra::bake::TransferStorage storage) {
  penumbra::bake::PackObject o;
  o.name = name;
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  o.normals = {{-0.577f, -0.577f, -0.577f}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  o.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  o.transferOrder = order;
  o.transferChannels = channels;
  o.transferStorage = storage;
  o.transfer.resize(order ? o.positions.size() * order * order * channels : 0);
  for (std::size_t i = 0; i < o.transfer.size(); ++i) o.transfer[i] = 0.01f * float(i % 37) - 0.1f;
  return o;
}

int write(const std::string& path, const penumbra::bake::PackBuilder& b) {
  const auto s = b.write(path);
  if (!s) std::fprintf(stderr, "%s\n", s.message().c_str());
  return s ? 0 : 1;
}

int writeOne(const std::string& path, std::initializer_list<penumbra::bake::PackObject> objects,
             const char* meta) {
  penumbra::bake::PackBuilder b;
  for (const auto& o : objects)
    if (!b.addObject(o)) return 1;
  if (meta && !b.setMetadataJson(meta)) return 1;
  return write(path, b);
}

// Order 2 (window factors 1 and 1/2), faces 2×2: small enough for the fuzzer's 64 KiB inputs.
penumbra::core::EnvironmentLighting smallLighting() {
  penumbra::core::EnvironmentLighting l;
  l.name = "sky";
  l.source = "sky.hdr";
  l.order = 2;
  for (int i = 0; i < 64; ++i) l.radiance.push_back({1.0 / (1 + i), 0.5, 0.25 * (i % 3)});
  l.window.mode = penumbra::core::ShWindow::kHann;
  l.window.shape = penumbra::core::ShWindow::kHann;
  l.window.width = 2;
  l.window.factors = {1.0, 0.5};
  for (int i = 0; i < 4; ++i) l.windowed.push_back(l.radiance[i] * (i == 0 ? 1.0 : 0.5));
  l.totalEnergy = 3;
  l.cube.kind = penumbra::core::EnvironmentMap::Kind::kCube;
  for (auto& f : l.cube.faces) {
    f = penumbra::core::ImageRgb(2, 2);
    for (std::size_t k = 0; k < f.rgb.size(); ++k) f.rgb[k] = 0.1f * float(k);
  }
  return l;
}

// Two objects (one an instance), three units, one environment.
penumbra::bake::PackSceneDesc smallScene() {
  using penumbra::bake::SceneUnitKind;
  penumbra::bake::PackSceneDesc d;
  d.name = "seed";
  d.seed = 7;
  d.units = {{"env.sky", SceneUnitKind::kEnvironment, "env.sky.pnb", 1},
             {"a.shadowed", SceneUnitKind::kShadowed, "a.shadowed.pnb", 2},
             {"a.wavelet", SceneUnitKind::kWavelet, "a.wavelet.pnb", 3}};
  d.environments = {{"sky", "maps/sky.hdr", 0}};
  penumbra::bake::PackSceneObject a;
  a.name = "a";
  a.hero = true;
  a.shUnit = 1;
  a.waveletUnit = 2;
  a.parts = {{"a", "a", glm::dmat4(1.0)}, {"a/1", "a/1", glm::dmat4(2.0)}};
  penumbra::bake::PackSceneObject b;
  b.name = "b";
  b.instanceOf = "a";
  b.shUnit = 1;
  b.parts = {{"b", "a", glm::dmat4(1.0)}};
  d.objects = {a, b};
  return d;
}

// Two single-sided MASK objects sharing one 2×2 image (MATL VTEX IMGE, then MATL VTEX) and a
// BLEND object with transmission and no texture (MATL alone).
penumbra::bake::PackBuilder materialPack() {
  using penumbra::bake::AlphaMode;
  using penumbra::bake::TransferStorage;
  auto texture = std::make_shared<penumbra::bake::Texture>();
  texture->name = "seed.png";
  texture->width = 2;
  texture->height = 2;
  texture->srgba8 = {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 255, 255, 255, 255};
  penumbra::bake::PackBuilder b;
  for (const char* name : {"leaf", "leaf2"}) {
    penumbra::bake::PackObject o = tetrahedron(name, 2, 1, TransferStorage::kFloat32);
    o.albedoInTransfer = false;
    o.material.doubleSided = false;
    o.material.alphaMode = AlphaMode::kMask;
    o.material.alphaCutoff = 0.25f;
    o.material.baseColorTexture = texture;
    o.texcoords = {{0, 0}, {1, 0}, {0, 1}, {1.5f, -0.5f}};
    if (!b.addObject(o)) std::fprintf(stderr, "material seed: %s refused\n", name);
  }
  penumbra::bake::PackObject glass = tetrahedron("glass", 0, 0, TransferStorage::kFloat32);
  glass.material.alphaMode = AlphaMode::kBlend;
  glass.material.baseColorFactor = {0.5f, 0.75f, 1.0f, 0.25f};
  glass.material.transmission = 0.875f;
  if (!b.addObject(glass)) std::fprintf(stderr, "material seed: glass refused\n");
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pack_fuzz_seeds DIR\n");
    return 1;
  }
  using penumbra::bake::TransferStorage;
  const std::string dir = argv[1];
  int bad = 0;
  bad +=
      writeOne(dir + "/mono_f32.pnb", {tetrahedron("a", 2, 1, TransferStorage::kFloat32)}, nullptr);
  bad +=
      writeOne(dir + "/rgb_f16.pnb", {tetrahedron("b", 3, 3, TransferStorage::kFloat16)}, nullptr);
  bad += writeOne(dir + "/two.pnb",
                  {tetrahedron("x", 1, 1, TransferStorage::kFloat32),
                   tetrahedron("y", 2, 3, TransferStorage::kFloat16)},
                  R"({"tool":"seed","kind":"sh-prt"})");
  bad += writeOne(dir + "/mesh_only.pnb", {tetrahedron("m", 0, 0, TransferStorage::kFloat32)},
                  nullptr);
  {
    penumbra::bake::PackBuilder b;
    bad += b.setEnvironment(smallLighting()) ? 0 : 1;
    bad += write(dir + "/environment.pnb", b);
  }
  {
    penumbra::bake::PackBuilder b;
    bad += b.setScene(smallScene()) ? 0 : 1;
    bad += write(dir + "/scene.pnb", b);
  }
  {
    const penumbra::bake::PackBuilder b = materialPack();
    bad += b.objectCount() == 3 ? 0 : 1;
    bad += write(dir + "/material.pnb", b);
  }
  return bad ? 1 : 0;
}
