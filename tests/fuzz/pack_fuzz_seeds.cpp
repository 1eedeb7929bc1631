// Writes a few small, valid .pnb packs (PackBuilder) as the pack reader fuzzer's seed corpus: one
// float32 mono object, one float16 RGB object, two objects with metadata, one without transfer.
#include <penumbra/bake/pack_writer.h>

#include <cstdio>
#include <string>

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

int writeOne(const std::string& path, std::initializer_list<penumbra::bake::PackObject> objects,
             const char* meta) {
  penumbra::bake::PackBuilder b;
  for (const auto& o : objects)
    if (!b.addObject(o)) return 1;
  if (meta && !b.setMetadataJson(meta)) return 1;
  const auto s = b.write(path);
  if (!s) std::fprintf(stderr, "%s\n", s.message().c_str());
  return s ? 0 : 1;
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
  return bad ? 1 : 0;
}
