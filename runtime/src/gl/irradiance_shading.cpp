// SH irradiance shading programs, per vertex and per fragment (Ramamoorthi & Hanrahan 2001).
#include <penumbra/gl/irradiance_shading.h>

#include "shader_sources.h"

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <string>
#include <utility>

namespace penumbra::gl {

const char* shadingRateName(ShadingRate r) {
  return r == ShadingRate::kPerVertex ? "vertex" : "fragment";
}

core::Expected<IrradianceShading> IrradianceShading::create(ShadingRate rate) {
  std::vector<ShaderSource> sources;
  if (rate == ShadingRate::kPerVertex) {
    sources = {
        {ShaderStage::kVertex, "irradiance_per_vertex.vert", shaders::k_irradiance_per_vertex_vert},
        {ShaderStage::kVertex, "sh_irradiance_eval.frag", shaders::k_sh_irradiance_eval_frag},
        {ShaderStage::kFragment, "surface_material.frag", shaders::k_surface_material_frag},
        {ShaderStage::kFragment, "irradiance_per_vertex.frag",
         shaders::k_irradiance_per_vertex_frag}};
  } else {
    sources = {
        {ShaderStage::kVertex, "irradiance_per_fragment.vert",
         shaders::k_irradiance_per_fragment_vert},
        {ShaderStage::kFragment, "irradiance_per_fragment.frag",
         shaders::k_irradiance_per_fragment_frag},
        {ShaderStage::kFragment, "sh_irradiance_eval.frag", shaders::k_sh_irradiance_eval_frag},
        {ShaderStage::kFragment, "surface_material.frag", shaders::k_surface_material_frag}};
  }
  auto program = Program::link(std::string("irradiance per-") + shadingRateName(rate), sources);
  if (!program) return core::Status::internal(program.status().message());
  IrradianceShading s(rate, std::move(program.value()));
  s.setLighting(1, {glm::dvec3(0.0)});
  s.setCamera(glm::dmat4(1.0), glm::dmat4(1.0));
  return s;
}

IrradianceShading::IrradianceShading(ShadingRate rate, Program program)
    : rate_(rate), program_(std::move(program)) {
  locModel_ = program_.uniformLocation("uModel");
  locView_ = program_.uniformLocation("uView");
  locProjection_ = program_.uniformLocation("uProjection");
  locNormalMatrix_ = program_.uniformLocation("uNormalMatrix");
  locAlbedo_ = program_.uniformLocation("uAlbedo");
  locOrder_ = program_.uniformLocation("uShOrder");
  locCoeffs_ = program_.uniformLocation("uShIrradiance");
  locRotation_ = program_.uniformLocation("uEnvRotation");
  surfaceUniforms_.locate(program_.id());
}

core::Status IrradianceShading::setLighting(int order, const std::vector<glm::dvec3>& irradiance,
                                            const glm::dmat3& rotation) {
  if (order < 1 || order > kMaxGlShOrder) {
    return core::Status::invalid("SH order " + std::to_string(order) +
                                 " is outside the GL shaders' range 1.." +
                                 std::to_string(kMaxGlShOrder));
  }
  if (irradiance.size() != std::size_t(order) * std::size_t(order)) {
    return core::Status::invalid("expected " + std::to_string(order * order) +
                                 " SH irradiance coefficients for order " + std::to_string(order) +
                                 ", got " + std::to_string(irradiance.size()));
  }
  float coeffs[kMaxGlShOrder * kMaxGlShOrder * 3] = {};
  for (std::size_t i = 0; i < irradiance.size(); ++i) {
    for (int c = 0; c < 3; ++c) coeffs[i * 3 + std::size_t(c)] = float(irradiance[i][c]);
  }
  const glm::mat3 r(rotation);
  program_.use();
  glUniform1i(locOrder_, order);
  glUniform3fv(locCoeffs_, kMaxGlShOrder * kMaxGlShOrder, coeffs);
  glUniformMatrix3fv(locRotation_, 1, GL_FALSE, glm::value_ptr(r));
  return core::Status::ok();
}

void IrradianceShading::setCamera(const glm::dmat4& view, const glm::dmat4& projection) {
  const glm::mat4 v(view), p(projection);
  program_.use();
  glUniformMatrix4fv(locView_, 1, GL_FALSE, glm::value_ptr(v));
  glUniformMatrix4fv(locProjection_, 1, GL_FALSE, glm::value_ptr(p));
}

void IrradianceShading::draw(const MeshBuffers& mesh, const glm::dmat4& model,
                             const glm::vec3& albedo) const {
  const glm::mat4 m(model);
  const glm::mat3 normalMatrix(glm::transpose(glm::inverse(glm::dmat3(model))));
  program_.use();
  glUniformMatrix4fv(locModel_, 1, GL_FALSE, glm::value_ptr(m));
  glUniformMatrix3fv(locNormalMatrix_, 1, GL_FALSE, glm::value_ptr(normalMatrix));
  glUniform3f(locAlbedo_, albedo.r, albedo.g, albedo.b);
  surfaceUniforms_.apply(surface_);
  mesh.draw();
}

}  // namespace penumbra::gl
