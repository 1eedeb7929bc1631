// Reflectance-field transport (Masselus et al. 2003) resampled to cube texels and compressed with
// the Haar + quantization machinery of Ng, Ramamoorthi & Hanrahan 2003 (core/wavelet_sparse.h),
// relit through runtime::WaveletRelighter; and the synthetic capture of a known scene.
#include <penumbra/bake/reflectance_field.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/core/haar2d.h>
#include <penumbra/runtime/reflectance_relight.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace penumbra::bake {
namespace {

struct Weight {
  std::uint32_t texel;
  float g;
};

// g_k(t) = w_k(ω_t)·ΔΩ_t / D_k, D_k = Σ_t w_k(ω_t)·W(ω_t)·ΔΩ_t with W = Σ_j w_j: for boxes
// (a partition, W = 1) D_k is the patch's measure and g_k averages the light over it; for
// overlapping Gaussians the division by the overlap W makes Σ_k ⟨L⟩_k·w_k reproduce a constant
// light exactly where W is constant (a quasi-interpolant). Weights below 1e-7 of a basis's
// largest are left out (a Gaussian's far tail).
std::vector<std::vector<Weight>> basisWeights(const std::vector<LightBasis>& bases, int n) {
  std::vector<std::vector<Weight>> out(bases.size());
  const std::size_t faceTexels = std::size_t(n) * std::size_t(n);
  if (bases.empty()) return out;
  if (bases.front().kind == LightBasisKind::kBox) {
    for (std::size_t k = 0; k < bases.size(); ++k) {
      const LightBasis& b = bases[k];
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x)
          out[k].push_back(
              {std::uint32_t(std::size_t(b.face) * faceTexels + std::size_t(y) * n + x),
               float(core::cubeTexelSolidAngle(n, x, y) / b.measure)});
    }
    return out;
  }
  const std::size_t lights = 6 * faceTexels;
  std::vector<double> w(bases.size() * lights), overlap(lights, 0.0), solid(lights);
  for (std::size_t t = 0; t < lights; ++t) {
    const int f = int(t / faceTexels), x = int(t % faceTexels % n), y = int(t % faceTexels / n);
    const glm::dvec3 d = core::cubeTexelDirection(core::CubeFace(f), n, x, y);
    solid[t] = core::cubeTexelSolidAngle(n, x, y);
    for (std::size_t k = 0; k < bases.size(); ++k) {
      w[k * lights + t] = lightBasisWeight(bases[k], n, d);
      overlap[t] += w[k * lights + t];
    }
  }
  for (std::size_t k = 0; k < bases.size(); ++k) {
    double denom = 0, peak = 0;
    for (std::size_t t = 0; t < lights; ++t) {
      denom += w[k * lights + t] * overlap[t] * solid[t];
      peak = std::max(peak, w[k * lights + t] * solid[t]);
    }
    for (std::size_t t = 0; t < lights; ++t) {
      const double v = w[k * lights + t] * solid[t];
      if (v >= 1e-7 * peak && denom > 0) out[k].push_back({std::uint32_t(t), float(v / denom)});
    }
  }
  return out;
}

}  // namespace

core::Expected<ReflectanceTransport> buildReflectanceTransport(
    const ReflectanceField& f, const core::WaveletBuildOptions& options) {
  const int n = f.cubeSize, cells = f.cells;
  const std::size_t lights = core::cubeWaveletCount(n);
  const std::size_t cellCount = std::size_t(cells) * std::size_t(cells);
  const std::size_t rows = std::size_t(f.width) * std::size_t(f.height);
  const auto weights = basisWeights(f.bases, n);
  std::vector<std::array<core::WaveletTransportBuilder, 3>> slices;
  slices.reserve(cellCount);
  for (std::size_t s = 0; s < cellCount; ++s)
    slices.push_back({core::WaveletTransportBuilder(n, options),
                      core::WaveletTransportBuilder(n, options),
                      core::WaveletTransportBuilder(n, options)});
  // One pixel's row at a time: T_p(i, t) = Σ_k I_k(p)·g_k(t)/cells_k over patch k's cells, then
  // the 2D Haar over the cells of each texel, then slice s's cube row to its builder.
  std::vector<float> row(cellCount * lights);
  std::vector<double> plane(cellCount);
  for (std::size_t p = 0; p < rows; ++p)
    for (int c = 0; c < 3; ++c) {
      std::fill(row.begin(), row.end(), 0.0f);
      for (std::size_t k = 0; k < f.bases.size(); ++k) {
        const LightBasis& b = f.bases[k];
        const float i = f.images[k].rgb[3 * p + std::size_t(c)];
        if (i == 0.0f) continue;
        const int cx0 = cells == 1 ? 0 : b.cx0, cy0 = cells == 1 ? 0 : b.cy0;
        const int cx1 = cells == 1 ? 1 : b.cx1, cy1 = cells == 1 ? 1 : b.cy1;
        const float v = i / float((cx1 - cx0) * (cy1 - cy0));
        for (int cy = cy0; cy < cy1; ++cy)
          for (int cx = cx0; cx < cx1; ++cx) {
            float* r =
                row.data() + (std::size_t(cy) * std::size_t(cells) + std::size_t(cx)) * lights;
            for (const Weight& w : weights[k]) r[w.texel] += v * w.g;
          }
      }
      if (cells > 1)
        for (std::size_t t = 0; t < lights; ++t) {
          for (std::size_t i = 0; i < cellCount; ++i) plane[i] = row[i * lights + t];
          core::haarForward2d(plane.data(), cells);
          for (std::size_t i = 0; i < cellCount; ++i) row[i * lights + t] = float(plane[i]);
        }
      for (std::size_t s = 0; s < cellCount; ++s)
        slices[s][std::size_t(c)].addTexelRow(row.data() + s * lights);
    }
  ReflectanceTransport out;
  out.cells = cells;
  out.width = f.width;
  out.height = f.height;
  for (auto& slice : slices) {
    std::array<core::WaveletTransport, 3> t;
    for (int c = 0; c < 3; ++c) {
      auto built = slice[std::size_t(c)].build();
      if (!built) return built.status();
      t[std::size_t(c)] = std::move(*built);
    }
    out.slices.push_back(std::move(t));
  }
  return out;
}

core::Expected<core::ImageRgb> relightLightField(const ReflectanceTransport& t,
                                                 const std::vector<core::EnvironmentMap>& cells) {
  if (t.slices.empty()) return core::Status::invalid("reflectance relighting: an empty transport");
  const int n = t.slices[0][0].faceSize;
  if (cells.size() != t.slices.size())
    return core::Status::invalid("the field has " + std::to_string(t.slices.size()) +
                                 " cells, the light " + std::to_string(cells.size()));
  auto lighting = runtime::lightFieldWavelets(cells, n);
  if (!lighting) return lighting.status();
  std::vector<std::array<core::WaveletTransportView, 3>> views;
  for (const auto& s : t.slices)
    views.push_back({core::viewOf(s[0]), core::viewOf(s[1]), core::viewOf(s[2])});
  core::ImageRgb image(t.width, t.height);
  if (core::Status s = runtime::relightReflectanceField(views, *lighting, image.rgb.data()); !s)
    return s;
  return image;
}

core::Expected<core::ImageRgb> relightReflectance(const ReflectanceTransport& t,
                                                  const core::EnvironmentMap& cube) {
  if (cube.kind != core::EnvironmentMap::Kind::kCube)
    return core::Status::invalid("reflectance relighting needs a cube lighting");
  if (t.slices.empty()) return core::Status::invalid("reflectance relighting: an empty transport");
  const int n = t.slices[0][0].faceSize;
  const core::EnvironmentMap lighting = core::lightingCube(cube, n, glm::dmat3(1.0));
  return relightLightField(t, std::vector<core::EnvironmentMap>(t.slices.size(), lighting));
}

core::Expected<SyntheticCapture> captureReflectanceField(const std::vector<MeshObject>& objects,
                                                         const WaveletCamera& camera,
                                                         const WaveletMaterial& material,
                                                         const WaveletBakeSettings& settings,
                                                         int basisCubeSize,
                                                         const std::vector<LightBasis>& bases) {
  WaveletBakeSettings s = settings;
  s.keepTexelRows = true;
  s.bits = 0;
  auto view = bakeWaveletImage(objects, camera, material, s);
  if (!view) return view.status();
  SyntheticCapture cap;
  cap.fineCubeSize = s.cubeSize;
  cap.fineRows = std::move(view->texelRows);
  ReflectanceField& f = cap.field;
  f.width = camera.width;
  f.height = camera.height;
  f.cubeSize = basisCubeSize;
  f.bases = bases;
  const int nf = s.cubeSize;
  const std::size_t lights = 6 * std::size_t(nf) * std::size_t(nf);
  const std::size_t rows = std::size_t(f.width) * std::size_t(f.height);
  // The light of basis k on the fine texels: w_k at each fine texel's centre (a box: the fine
  // texels inside the patch, exactly, when nf is a multiple of the basis cube size).
  for (const LightBasis& b : bases) {
    std::vector<std::pair<std::uint32_t, double>> light;
    const bool scaledBox = b.kind == LightBasisKind::kBox && nf % basisCubeSize == 0;
    if (scaledBox) {
      const int r = nf / basisCubeSize;  // fine texels per basis texel, along each axis
      for (int y = b.y0 * r; y < b.y1 * r; ++y)
        for (int x = b.x0 * r; x < b.x1 * r; ++x)
          light.emplace_back(std::uint32_t((b.face * nf + y) * nf + x), b.exposure);
    }
    for (int face = 0; face < 6 && !scaledBox; ++face)
      for (int y = 0; y < nf; ++y)
        for (int x = 0; x < nf; ++x) {
          const double w = lightBasisWeight(
              b, basisCubeSize, core::cubeTexelDirection(core::CubeFace(face), nf, x, y));
          if (w > 0) light.emplace_back(std::uint32_t((face * nf + y) * nf + x), w * b.exposure);
        }
    core::ImageRgb img(f.width, f.height);
    for (std::size_t p = 0; p < rows; ++p) {
      double sum = 0;
      const float* row = cap.fineRows.data() + p * lights;
      for (const auto& [t, w] : light) sum += w * row[t];
      for (int c = 0; c < 3; ++c) img.rgb[3 * p + std::size_t(c)] = float(sum);
    }
    f.images.push_back(std::move(img));
  }
  f.measuredImages = bases.size();
  return cap;
}

core::ImageRgb directRender(const SyntheticCapture& cap, const core::EnvironmentMap& cube) {
  const int nf = cap.fineCubeSize;
  const core::EnvironmentMap lighting = core::lightingCube(cube, nf, glm::dmat3(1.0));
  const std::size_t faceTexels = std::size_t(nf) * std::size_t(nf), lights = 6 * faceTexels;
  core::ImageRgb img(cap.field.width, cap.field.height);
  for (std::size_t p = 0; p < img.texels(); ++p) {
    double sum[3] = {0, 0, 0};
    const float* row = cap.fineRows.data() + p * lights;
    for (std::size_t t = 0; t < lights; ++t) {
      if (row[t] == 0.0f) continue;
      const float* l = &lighting.faces[t / faceTexels].rgb[3 * (t % faceTexels)];
      for (int c = 0; c < 3; ++c) sum[c] += double(row[t]) * l[c];
    }
    for (int c = 0; c < 3; ++c) img.rgb[3 * p + std::size_t(c)] = float(sum[c]);
  }
  return img;
}

}  // namespace penumbra::bake
