// Runtime lighting: radiance SH rotated into each object's bake frame per frame (Sloan, Kautz &
// Snyder 2002, §5: rotate the lighting, not the transfer).
#include <penumbra/runtime/lighting.h>

#include <penumbra/core/sh.h>
#include <penumbra/core/sh_rotation.h>

#include <glm/mat3x3.hpp>

#include <cmath>
#include <string>

namespace penumbra::runtime {
namespace {

std::vector<glm::dvec3> rotated(const std::vector<glm::dvec3>& in, int order, const glm::dmat3& r) {
  const core::ShRotation rot(order, r);
  std::vector<glm::dvec3> out(in.size());
  // ShRotation works on strided doubles; glm::dvec3 is three packed doubles.
  for (int c = 0; c < 3; ++c) rot.apply(&in[0][c], &out[0][c], 3);
  return out;
}

bool isRotation(const glm::dmat3& m) {
  const glm::dmat3 g = glm::transpose(m) * m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::fabs(g[i][j] - (i == j ? 1.0 : 0.0)) > 1e-6) return false;
  return std::fabs(glm::determinant(m) - 1.0) < 1e-6;
}

}  // namespace

Lighting::Builder& Lighting::Builder::radiance(int order, std::vector<glm::dvec3> coefficients) {
  order_ = order;
  coefficients_ = std::move(coefficients);
  return *this;
}

Lighting::Builder& Lighting::Builder::rotation(const glm::dmat3& worldFromMap) {
  rotation_ = worldFromMap;
  return *this;
}

core::Expected<Lighting> Lighting::Builder::build() const {
  if (order_ < 1 || order_ > core::kMaxShOrder)
    return core::Status::invalid("Lighting: order " + std::to_string(order_) + " outside 1.." +
                                 std::to_string(core::kMaxShOrder));
  if (coefficients_.size() != std::size_t(core::shCount(order_)))
    return core::Status::invalid("Lighting: " + std::to_string(coefficients_.size()) +
                                 " coefficients for order " + std::to_string(order_) +
                                 " (expected " + std::to_string(core::shCount(order_)) + ")");
  for (const glm::dvec3& c : coefficients_)
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
      return core::Status::invalid("Lighting: non-finite coefficient");
  if (!isRotation(rotation_)) return core::Status::invalid("Lighting: rotation is not a rotation");
  Lighting l;
  l.order_ = order_;
  l.world_ = rotated(coefficients_, order_, rotation_);
  return l;
}

void Lighting::inObjectFrame(const glm::dmat3& worldFromBake, int order,
                             std::vector<glm::vec3>* out) const {
  const std::vector<glm::dvec3> local = rotated(world_, order_, glm::transpose(worldFromBake));
  out->assign(std::size_t(core::shCount(order)), glm::vec3(0.0f));
  const std::size_t n = std::min(out->size(), local.size());
  for (std::size_t i = 0; i < n; ++i) (*out)[i] = glm::vec3(local[i]);
}

}  // namespace penumbra::runtime
