// Streamed per-vertex colour program (the CPU-relit wavelet path, Ng, Ramamoorthi & Hanrahan 2003).
#include <penumbra/gl/vertex_color_shading.h>

#include "shader_sources.h"

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <utility>

namespace penumbra::gl {

core::Expected<VertexColorShading> VertexColorShading::create() {
  auto program = Program::link(
      "vertex colour",
      {{ShaderStage::kVertex, "vertex_color.vert", shaders::k_vertex_color_vert},
       {ShaderStage::kFragment, "vertex_radiance.frag", shaders::k_vertex_radiance_frag},
       {ShaderStage::kFragment, "surface_material.frag", shaders::k_surface_material_frag}});
  if (!program) return core::Status::internal(program.status().message());
  VertexColorShading s(std::move(program.value()));
  s.setCamera(glm::dmat4(1.0), glm::dmat4(1.0));
  return s;
}

VertexColorShading::VertexColorShading(Program program) : program_(std::move(program)) {
  locModel_ = program_.uniformLocation("uModel");
  locView_ = program_.uniformLocation("uView");
  locProjection_ = program_.uniformLocation("uProjection");
  locColorScale_ = program_.uniformLocation("uColorScale");
  surfaceUniforms_.locate(program_.id());
}

void VertexColorShading::setCamera(const glm::dmat4& view, const glm::dmat4& projection) {
  const glm::mat4 v(view), p(projection);
  program_.use();
  glUniformMatrix4fv(locView_, 1, GL_FALSE, glm::value_ptr(v));
  glUniformMatrix4fv(locProjection_, 1, GL_FALSE, glm::value_ptr(p));
}

void VertexColorShading::draw(StreamedColorMesh& mesh, const glm::dmat4& model) const {
  const glm::mat4 m(model);
  program_.use();
  glUniformMatrix4fv(locModel_, 1, GL_FALSE, glm::value_ptr(m));
  glUniform3f(locColorScale_, colorScale_.x, colorScale_.y, colorScale_.z);
  surfaceUniforms_.apply(surface_);
  mesh.draw();
}

}  // namespace penumbra::gl
