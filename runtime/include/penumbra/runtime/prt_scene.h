// Baked SH PRT objects held by the runtime (Sloan, Kautz & Snyder 2002): per vertex a transfer
// vector T so that exit radiance B = Σ_i L_i T_i for distant lighting L (runtime/lighting.h).
//
// A PrtScene is made once from a validated pack (runtime/pack.h) and owns copies of what it needs
// (float16 transfer is widened to float), so the pack may be closed afterwards. Immutable after
// construction; relight() is safe to call from several threads at once.
#pragma once

#include <penumbra/core/status.h>
#include <penumbra/runtime/lighting.h>
#include <penumbra/runtime/pack.h>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::runtime {

struct PrtObject {
  std::string name;
  int order = 0;     // SH order n: n² coefficients per channel
  int channels = 0;  // 1 (mono transfer, times albedo) or 3 (RGB transfer)
  bool albedoInTransfer = false;
  glm::vec3 albedo{1.0f};
  glm::dmat4 worldFromObject{1.0};
  std::vector<glm::vec3> positions;  // object space
  std::vector<glm::vec3> normals;    // object space
  std::vector<std::uint32_t> indices;
  std::vector<float> transfer;  // (v·order² + k)·channels + c

  std::size_t vertexCount() const { return positions.size(); }
  // The factor applied to Σ L_i T_i per channel: albedo when it is not inside T, else 1.
  glm::vec3 outputScale() const { return albedoInTransfer ? glm::vec3(1.0f) : albedo; }
};

// B = outputScale · Σ_i L_i T_i per vertex of `object`, summed in double, for `lighting` of any
// length: terms beyond object.order² are ignored, missing ones count as 0 (a lower order drawn).
void relightPrtObject(const PrtObject& object, const std::vector<glm::vec3>& lighting,
                      std::vector<glm::vec3>* out);

class PrtScene {
 public:
  // Objects of the pack that carry transfer (others are skipped). Fails when none does.
  static core::Expected<PrtScene> fromPack(const PackView& pack);

  std::size_t objectCount() const { return objects_.size(); }
  const PrtObject& object(std::size_t i) const { return objects_[i]; }
  int maxOrder() const;

  // CPU reference of the GL program: per vertex B = outputScale · Σ_i L_i T_i with `lighting`
  // the order² RGB coefficients already in the object's frame (Lighting::inObjectFrame). Sums in
  // double. `out` is resized to the vertex count.
  void relight(std::size_t objectIndex, const std::vector<glm::vec3>& lighting,
               std::vector<glm::vec3>* out) const;

 private:
  std::vector<PrtObject> objects_;
};

}  // namespace penumbra::runtime
