// Glossy PRT on the CPU (Sloan, Kautz & Snyder 2002 §6; CPCA: Sloan, Hall, Hart & Snyder 2003):
// the per-frame cluster projection, per-vertex transferred radiance and the reference shading the
// vertex program (runtime/src/gl/shaders/glossy_transfer.vert) is tested against.
#include <penumbra/core/sh.h>
#include <penumbra/runtime/glossy_transfer.h>

namespace penumbra::runtime {

std::size_t GlossyTransferView::storedBytes() const {
  if (storage == GlossyStorage::kMatrices) return std::size_t(vertices) * dimension() * 4;
  const std::size_t w = weightType == GlossyWeightType::kFloat32 ? 4 : 2;
  return std::size_t(clusters) * (vectors + 1) * dimension() * 4 + std::size_t(vertices) * 4 +
         std::size_t(vertices) * vectors * w +
         (weightType == GlossyWeightType::kInt16 ? std::size_t(clusters) * vectors * 4 : 0);
}

std::vector<double> glossyLobe(const GlossyTransferView& view) {
  return core::lobeFactors(view.material.lobe, view.material.parameter, view.order);
}

void applyTransferMatrix(int order, int channels, const float* m, const glm::vec3* lighting,
                         glm::vec3* out) {
  const int n2 = core::shCount(order);
  for (int i = 0; i < n2; ++i) {
    glm::vec3 t(0.0f);
    const float* row = m + std::size_t(i) * std::size_t(n2) * std::size_t(channels);
    if (channels == 1) {
      for (int j = 0; j < n2; ++j) t += row[j] * lighting[j];
    } else {
      for (int j = 0; j < n2; ++j)
        t += glm::vec3(row[3 * j], row[3 * j + 1], row[3 * j + 2]) * lighting[j];
    }
    out[i] = t;
  }
}

void projectGlossyLighting(const GlossyTransferView& v, const glm::vec3* lighting, glm::vec3* out) {
  const std::size_t rows = std::size_t(v.clusters) * (v.vectors + 1), n2 = v.coefficients();
  for (std::size_t r = 0; r < rows; ++r)
    applyTransferMatrix(v.order, v.channels, v.basis + r * v.dimension(), lighting, out + r * n2);
}

void glossyTransferredRadiance(const GlossyTransferView& v, std::uint32_t vertex,
                               const glm::vec3* lighting, const glm::vec3* projected,
                               glm::vec3* out) {
  const std::size_t n2 = v.coefficients();
  if (v.storage == GlossyStorage::kMatrices) {
    applyTransferMatrix(v.order, v.channels, v.matrices + std::size_t(vertex) * v.dimension(),
                        lighting, out);
    return;
  }
  const glm::vec3* p = projected + std::size_t(v.clusterOf[vertex]) * (v.vectors + 1) * n2;
  for (std::size_t i = 0; i < n2; ++i) out[i] = p[i];
  for (std::uint32_t k = 0; k < v.vectors; ++k) {
    const float w = v.weight(vertex, k);
    const glm::vec3* pk = p + (k + 1) * n2;
    for (std::size_t i = 0; i < n2; ++i) out[i] += w * pk[i];
  }
}

glm::dvec3 glossyExitRadiance(int order, const std::vector<double>& lobe, const glm::vec3* t,
                              const glm::dvec3& reflected, const float specular[3]) {
  double y[core::kMaxShOrder * core::kMaxShOrder];
  core::shEvaluate(order, reflected, y);
  glm::dvec3 b(0.0);
  for (int i = 0; i < core::shCount(order); ++i)
    b += lobe[std::size_t(core::shBand(i))] * y[i] * glm::dvec3(t[i]);
  return b * glm::dvec3(specular[0], specular[1], specular[2]);
}

}  // namespace penumbra::runtime
