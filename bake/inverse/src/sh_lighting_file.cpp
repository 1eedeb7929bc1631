// The SH lighting JSON of the irradiance and inverse-lighting commands, read back.
#include <penumbra/bake/sh_lighting_file.h>

#include <penumbra/bake/input_file.h>

#include <nlohmann/json.hpp>

#include <cmath>

namespace penumbra::bake {

core::Expected<ShLightingFile> readShLightingFile(const std::string& path) {
  std::string text;
  if (core::Status s = readInputFile(path, &text, std::uint64_t(16) << 20); !s) return s;
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object())
    return core::Status::invalid(path + ": not a JSON object");
  const auto it = doc.find("radiance_sh");
  if (it == doc.end() || !it->is_array())
    return core::Status::invalid(path +
                                 ": no \"radiance_sh\" array (expected the JSON of "
                                 "penumbra-bake irradiance or inverse-lighting)");
  const std::size_t count = it->size();
  int order = 0;
  while (std::size_t(order + 1) * std::size_t(order + 1) <= count && order < 8) ++order;
  if (count == 0 || std::size_t(order) * std::size_t(order) != count)
    return core::Status::invalid(path + ": \"radiance_sh\" holds " + std::to_string(count) +
                                 " entries, not order^2 for an order in 1..8");
  if (const auto o = doc.find("order"); o != doc.end() && (!o->is_number_integer() || *o != order))
    return core::Status::invalid(path + ": \"order\" disagrees with the " + std::to_string(count) +
                                 " entries of \"radiance_sh\"");
  ShLightingFile out;
  out.order = order;
  for (std::size_t i = 0; i < count; ++i) {
    const nlohmann::json& e = (*it)[i];
    if (!e.is_array() || e.size() != 3 || !e[0].is_number() || !e[1].is_number() ||
        !e[2].is_number())
      return core::Status::invalid(path + ": radiance_sh[" + std::to_string(i) +
                                   "] is not [r, g, b]");
    const glm::dvec3 v(e[0].get<double>(), e[1].get<double>(), e[2].get<double>());
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      return core::Status::invalid(path + ": radiance_sh[" + std::to_string(i) + "] is not finite");
    out.radiance.push_back(v);
  }
  return out;
}

}  // namespace penumbra::bake
