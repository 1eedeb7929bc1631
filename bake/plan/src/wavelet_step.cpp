// Scene bake's wavelet step: bake/wavelet's bakeWaveletTransport (Ng, Ramamoorthi & Hanrahan 2003)
// on a hero and its ray scene.
#include "wavelet_step.h"

#if defined(PENUMBRA_HAVE_WAVELET_BAKE)
#include <penumbra/bake/wavelet_bake.h>
#endif

#include <type_traits>
#include <utility>

namespace penumbra::bake {
namespace {

// Pack format 1.1 gives PackObject wavelet fields; detect them so this file builds against a
// pack writer with or without them.
template <typename P, typename = void>
struct HasWaveletFields : std::false_type {};
template <typename P>
struct HasWaveletFields<P, std::void_t<decltype(std::declval<P&>().hasWavelet)>> : std::true_type {
};

#if defined(PENUMBRA_HAVE_WAVELET_BAKE)
template <typename P>
bool attachWavelet(P& object, WaveletObjectTransport& t) {
  if constexpr (HasWaveletFields<P>::value) {
    object.hasWavelet = true;
    object.wavelet = std::move(t.transport);
    return true;
  } else {
    (void)object, (void)t;
    return false;
  }
}
#endif

}  // namespace

core::Expected<WaveletStepResult> runWaveletStep(const std::vector<MeshObject>& scene,
                                                 const std::vector<std::string>& heroes,
                                                 const AllFrequencyEffect& effect,
                                                 std::uint64_t seed, int threads,
                                                 std::vector<PackObject>* heroPack) {
  WaveletStepResult r;
#if defined(PENUMBRA_HAVE_WAVELET_BAKE)
  WaveletBakeSettings s;
  s.cubeSize = effect.cube;
  s.bits = effect.bits;
  s.raysPerTexel = effect.raysPerTexel;
  s.seed = seed;
  s.threads = threads;
  s.heroObjects = heroes;
  WaveletBakeStats stats;
  auto baked = bakeWaveletTransport(scene, s, &stats);
  if (!baked) return baked.status();
  r.rows = stats.rows;
  r.raysCast = stats.raysCast;
  r.nonZeros = stats.nonZeros;
  r.matrixBytes = stats.matrixBytes;
  r.stored = true;
  for (WaveletObjectTransport& t : *baked) {
    bool found = false;
    for (PackObject& o : *heroPack)
      if (o.name == t.name) {
        found = true;
        r.stored = attachWavelet(o, t) && r.stored;
      }
    if (!found) return core::Status::internal("wavelet rows for unknown object " + t.name);
  }
  if (!r.stored) r.note = "this build's pack writer (bake/pack) cannot store wavelet chunks yet";
#else
  (void)scene, (void)heroes, (void)effect, (void)seed, (void)threads, (void)heroPack;
  r.note = "this build has no wavelet bake library (bake/wavelet)";
#endif
  return r;
}

}  // namespace penumbra::bake
