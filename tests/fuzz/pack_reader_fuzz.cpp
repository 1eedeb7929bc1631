// libFuzzer entry point for the .pnb reader (runtime/src/runtime/pack_*.cpp). Built by
// tests/fuzz/fuzz.cmake when the compiler is clang (tools/fuzz/run_fuzzers.sh), seeded with the
// small packs of pack_fuzz_seeds.cpp; by hand:
//   ./penumbra_fuzz_pack_reader -max_len=65536 corpus/
// Both with and without payload checksums, so mutations reach the structural checks too.
#include <penumbra/runtime/pack.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The reader wants 4-byte alignment (64 as from mmap); libFuzzer's buffer promises none.
  std::vector<std::uint64_t> storage(size / 8 + 8);
  auto* p = reinterpret_cast<unsigned char*>(storage.data());
  p += (64 - reinterpret_cast<std::uintptr_t>(p) % 64) % 64;
  if (size > 0) std::memcpy(p, data, size);
  for (bool checksums : {true, false}) {
    penumbra::runtime::PackOptions options;
    options.verifyPayloadChecksums = checksums;
    auto view = penumbra::runtime::PackView::parse(p, size, "fuzz", options);
    if (!view) continue;
    // Read everything an accepted view hands out.
    volatile float sink = 0;
    for (std::size_t i = 0; i < view->objectCount(); ++i) {
      for (float x : view->positions(i)) sink = sink + x;
      for (float x : view->normals(i)) sink = sink + x;
      for (std::uint32_t k : view->indices(i)) sink = sink + view->positions(i)[3 * k];
      std::vector<float> t(view->object(i).transferValueCount());
      view->copyTransferFloat32(i, t.data(), t.size());
      for (float x : t) sink = sink + x;
      (void)view->findObject(view->object(i).name);
      const penumbra::runtime::PackObjectInfo& info = view->object(i);
      sink = sink + info.material.alphaCutoff + info.material.baseColorFactor[3] +
             info.material.transmission;
      for (float x : view->texcoords(i)) sink = sink + x;
      const penumbra::runtime::PackImage image = view->baseColorImage(i);
      if (info.hasTexture) {
        // The last texel of the last row, then every byte.
        sink = sink + image.srgba8[std::size_t{image.width} * image.height * 4 - 1];
      }
      for (std::uint8_t c : image.srgba8) sink = sink + c;
    }
    for (char c : view->metadataJson()) sink = sink + c;
    if (view->hasEnvironment()) {
      const penumbra::core::EnvironmentLighting l = view->environment();
      for (const auto& f : l.cube.faces) {
        for (float x : f.rgb) sink = sink + x;
      }
      sink = sink + float(l.radiance.size() + l.windowed.size() + l.window.factors.size());
    }
    if (const penumbra::runtime::SceneManifestView* m = view->scene()) {
      for (const auto& u : m->units) sink = sink + u.id.back() + u.file.back();
      for (const auto& e : m->environments) sink = sink + e.name.back() + e.source.back();
      for (const auto& o : m->objects) {
        sink = sink + m->parts[o.firstPart + o.partCount - 1].name.back() + o.instanceOf.size();
      }
      for (const auto& p : m->parts) sink = sink + p.packObject.back();
    }
  }
  return 0;
}
