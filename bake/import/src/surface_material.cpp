// Base-colour textures (sRGB decode, box mip chain, trilinear lookups) and the transmittance of a
// glTF material (glTF 2.0 §3.9.4 alpha coverage, KHR_materials_transmission) for bakes.
#include <penumbra/bake/scene_mesh.h>

#include <algorithm>
#include <cmath>

namespace penumbra::bake {
namespace {

float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

int wrap(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

const char* alphaModeName(AlphaMode m) {
  switch (m) {
    case AlphaMode::kMask:
      return "MASK";
    case AlphaMode::kBlend:
      return "BLEND";
    default:
      return "OPAQUE";
  }
}

glm::vec4 Texture::texel(int x, int y) const {
  build();
  const Level& l = levels_[0];
  return l
      .rgba[std::size_t(wrap(y, l.height)) * std::size_t(l.width) + std::size_t(wrap(x, l.width))];
}

// Colour is averaged in linear light (sRGB decoded first), so a checkerboard's mean is the mean
// of its linear values, not the decode of the mean code value.
void Texture::build() const {
  std::call_once(built_, [this] { buildLevels(); });
}

void Texture::buildLevels() const {
  if (width <= 0 || height <= 0 || srgba8.size() < std::size_t(width) * std::size_t(height) * 4) {
    levels_.push_back({1, 1, {glm::vec4(1.0f)}});
    return;
  }
  Level base{width, height, std::vector<glm::vec4>(std::size_t(width) * std::size_t(height))};
  for (std::size_t i = 0; i < base.rgba.size(); ++i) {
    const std::uint8_t* p = &srgba8[i * 4];
    base.rgba[i] = glm::vec4(srgbToLinear(p[0] / 255.0f), srgbToLinear(p[1] / 255.0f),
                             srgbToLinear(p[2] / 255.0f), p[3] / 255.0f);
  }
  levels_.push_back(std::move(base));
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& up = levels_.back();
    Level next{std::max(1, up.width / 2), std::max(1, up.height / 2), {}};
    next.rgba.resize(std::size_t(next.width) * std::size_t(next.height));
    for (int y = 0; y < next.height; ++y)
      for (int x = 0; x < next.width; ++x) {
        glm::vec4 sum(0.0f);
        int n = 0;
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) {
            const int sx = std::min(up.width - 1, 2 * x + dx),
                      sy = std::min(up.height - 1, 2 * y + dy);
            sum += up.rgba[std::size_t(sy) * std::size_t(up.width) + std::size_t(sx)];
            ++n;
          }
        next.rgba[std::size_t(y) * std::size_t(next.width) + std::size_t(x)] = sum / float(n);
      }
    levels_.push_back(std::move(next));
  }
}

glm::vec4 Texture::bilinear(const Level& l, const glm::vec2& uv) const {
  const double fx = double(uv.x) * l.width - 0.5, fy = double(uv.y) * l.height - 0.5;
  const double x0 = std::floor(fx), y0 = std::floor(fy);
  const float ax = float(fx - x0), ay = float(fy - y0);
  auto at = [&](double x, double y) {
    const int xi = wrap(int(std::fmod(x, double(l.width))), l.width);
    const int yi = wrap(int(std::fmod(y, double(l.height))), l.height);
    return l.rgba[std::size_t(yi) * std::size_t(l.width) + std::size_t(xi)];
  };
  const glm::vec4 top = glm::mix(at(x0, y0), at(x0 + 1, y0), ax);
  const glm::vec4 bottom = glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), ax);
  return glm::mix(top, bottom, ay);
}

glm::vec4 Texture::sample(const glm::vec2& uv, double footprint) const {
  build();
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return levels_[0].rgba[0];
  const double lod =
      std::clamp(std::log2(std::max(footprint, 1.0)), 0.0, double(levels_.size() - 1));
  const std::size_t k = std::size_t(lod);
  const float t = float(lod - double(k));
  const glm::vec4 a = bilinear(levels_[k], uv);
  if (t == 0.0f || k + 1 >= levels_.size()) return a;
  return glm::mix(a, bilinear(levels_[k + 1], uv), t);
}

float SurfaceMaterial::transmittance(const glm::vec2& uv) const {
  if (occludesFully()) return 0.0f;
  float alpha = baseColorFactor.a;
  if (baseColorTexture) alpha *= baseColorTexture->sample(uv).a;
  float through = 0.0f;
  if (alphaMode == AlphaMode::kMask) through = alpha < alphaCutoff ? 1.0f : 0.0f;
  if (alphaMode == AlphaMode::kBlend) through = 1.0f - std::clamp(alpha, 0.0f, 1.0f);
  if (through < 1.0f) through = std::max(through, std::clamp(transmission, 0.0f, 1.0f));
  return through;
}

}  // namespace penumbra::bake
