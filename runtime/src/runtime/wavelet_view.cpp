// A pack's wavelet arrays as core::WaveletTransportView: the relighter reads the mapped file.
#include <penumbra/runtime/pack.h>
#include <penumbra/runtime/wavelet_relight.h>

namespace penumbra::runtime {

core::WaveletTransportView waveletTransportView(const PackView& pack, std::size_t object) {
  core::WaveletTransportView v;
  const PackWaveletInfo* w = pack.wavelet(object);
  if (!w) return v;
  const PackView::WaveletArrays a = pack.waveletArrays(object);
  v.faceSize = int(w->faceSize);
  v.rows = w->rows;
  v.quantized = w->quantized;
  v.bits = int(w->bits);
  v.lights = std::size_t(w->lights);
  v.runs = std::size_t(w->runs);
  v.nonZeros = std::size_t(w->nonZeros);
  v.lightRunBegin = a.lightRunBegin.data();
  v.runBlock = a.runBlock.data();
  v.runScale = w->quantized ? a.runScale.data() : nullptr;
  v.runNnzBegin = a.runNnzBegin.data();
  v.rowInBlock = a.rowInBlock.data();
  v.qvalue = w->quantized ? a.qvalue.data() : nullptr;
  v.fvalue = w->quantized ? nullptr : a.fvalue.data();
  v.columnNorm = a.columnNorm.data();
  v.albedo = a.albedo.data();
  return v;
}

}  // namespace penumbra::runtime
