// The cosine-weighted BRDF tabulated in the global frame over normal and view directions, one
// sparse Haar cube per entry (Ng, Ramamoorthi & Hanrahan, "Triple Product Wavelet Integrals for
// All-Frequency Relighting", SIGGRAPH 2004, section 6).
#include <penumbra/core/brdf_table.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/haar2d.h>
#include <penumbra/core/wavelet_cube.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace penumbra::core {

namespace {
// Entries computed in parallel before entering the (serial, entry-order) builder.
constexpr std::size_t kBatch = 256;
}  // namespace

Status validateBrdfTableLayout(const BrdfTableLayout& l) {
  if (!isHaarSize(l.faceSize) || l.faceSize > kHaarRowsMaxFace)
    return Status::usage("BRDF table cube size " + std::to_string(l.faceSize) +
                         " must be a power of two in 1..256");
  if (l.normalFaceSize < 1 || l.normalFaceSize > kBrdfTableMaxSlotFace)
    return Status::usage("BRDF table normal resolution " + std::to_string(l.normalFaceSize) +
                         " must lie in 1..64");
  if (l.viewFaceSize < 1 || l.viewFaceSize > kBrdfTableMaxSlotFace)
    return Status::usage("BRDF table view resolution " + std::to_string(l.viewFaceSize) +
                         " must lie in 1..64");
  return Status::ok();
}

std::uint32_t cubeSlotOf(const glm::dvec3& d, int m) {
  double u = 0, v = 0;
  const int face = int(cubeFaceOf(d, &u, &v));
  const int i = std::clamp(int(std::floor((u + 1.0) * 0.5 * m)), 0, m - 1);
  const int j = std::clamp(int(std::floor((v + 1.0) * 0.5 * m)), 0, m - 1);
  return std::uint32_t((face * m + j) * m + i);
}

glm::dvec3 cubeSlotDirection(std::uint32_t s, int m) {
  const std::uint32_t faceN = std::uint32_t(m) * std::uint32_t(m);
  const int face = int(s / faceN), k = int(s % faceN);
  return cubeTexelDirection(static_cast<CubeFace>(face), m, k % m, k / m);
}

namespace {
// Texel centres and exact solid angles of one cube resolution, shared by every entry.
struct CubeTexels {
  std::vector<glm::dvec3> direction;  // 6N², face-major
  std::vector<double> solidAngle;     // N² (the same on every face)
  explicit CubeTexels(int n) {
    const std::size_t faceN = std::size_t(n) * std::size_t(n);
    direction.resize(6 * faceN);
    solidAngle.resize(faceN);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) solidAngle[std::size_t(j) * n + i] = cubeTexelSolidAngle(n, i, j);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          direction[f * faceN + std::size_t(j) * n + i] =
              cubeTexelDirection(static_cast<CubeFace>(f), n, i, j);
  }
};

void entryTexels(const BrdfLobe& lobe, const CubeTexels& cube, const glm::dvec3& normal,
                 const glm::dvec3& view, double* texels) {
  const std::size_t faceN = cube.solidAngle.size();
  for (std::size_t t = 0; t < cube.direction.size(); ++t) {
    const glm::dvec3& w = cube.direction[t];
    const double cosine = glm::dot(normal, w);
    texels[t] = cosine > 0.0
                    ? evaluateBrdf(lobe, normal, w, view) * cosine * cube.solidAngle[t % faceN]
                    : 0.0;
  }
}
}  // namespace

void brdfEntryTexels(const BrdfLobe& lobe, int n, const glm::dvec3& normal, const glm::dvec3& view,
                     double* texels) {
  entryTexels(lobe, CubeTexels(n), normal, view, texels);
}

Expected<BrdfTable> buildBrdfTable(const BrdfLobe& lobe, const BrdfTableLayout& layout,
                                   const HaarRowsOptions& options, JobSystem* jobs) {
  if (Status s = validateBrdfTableLayout(layout); !s) return s;
  if (Status s = validateBrdfLobe(lobe); !s) return Status::usage(s.message());
  const int n = layout.faceSize;
  const std::size_t lights = cubeWaveletCount(n);
  const std::size_t views = brdfViewSlots(layout, lobe);
  const std::size_t entries = brdfNormalSlots(layout) * views;
  HaarRowsBuilder builder(n, options);
  const CubeTexels cube(n);
  struct Row {
    std::vector<std::uint32_t> index;
    std::vector<float> value;
  };
  std::vector<Row> rows(kBatch);
  JobSystem& js = jobs ? *jobs : defaultJobSystem();
  const int parts = std::max(1, js.concurrency());
  for (std::size_t b0 = 0; b0 < entries; b0 += kBatch) {
    const std::size_t b1 = std::min(entries, b0 + kBatch);
    parallelFor(&js, parts, [&](int part) {
      std::vector<double> texels(lights);
      for (std::size_t e = b0 + std::size_t(part); e < b1; e += std::size_t(parts)) {
        const glm::dvec3 normal =
            cubeSlotDirection(std::uint32_t(e / views), layout.normalFaceSize);
        // A view-independent lobe's one slot: the normal itself (any view gives the same entry).
        const glm::dvec3 view =
            lobe.viewDependent() ? cubeSlotDirection(std::uint32_t(e % views), layout.viewFaceSize)
                                 : normal;
        entryTexels(lobe, cube, normal, view, texels.data());
        cubeHaarForward(texels.data(), n);
        Row& r = rows[e - b0];
        r.index.clear();
        r.value.clear();
        for (std::size_t j = 0; j < lights; ++j) {
          const float v = float(texels[j]);
          if (v != 0.0f) {
            r.index.push_back(std::uint32_t(j));
            r.value.push_back(v);
          }
        }
      }
    });
    for (std::size_t e = b0; e < b1; ++e) {
      const Row& r = rows[e - b0];
      builder.addSparseHaarRow(r.index.data(), r.value.data(), r.index.size());
    }
  }
  Expected<HaarRows> built = builder.build();
  if (!built) return built.status();
  BrdfTable table;
  table.layout = layout;
  table.lobe = lobe;
  table.rows = std::move(*built);
  return table;
}

}  // namespace penumbra::core
