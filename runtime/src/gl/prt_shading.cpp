// SH PRT vertex program B = scale · Σ L_i T_i (Sloan, Kautz & Snyder 2002), lighting as a uniform
// array, transfer from a buffer texture.
#include <penumbra/gl/prt_shading.h>

#include "shader_sources.h"

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <string>
#include <utility>

namespace penumbra::gl {

core::Expected<PrtShading> PrtShading::create() {
  auto program = Program::link(
      "prt transfer",
      {{ShaderStage::kVertex, "prt_transfer.vert", shaders::k_prt_transfer_vert},
       {ShaderStage::kFragment, "vertex_radiance.frag", shaders::k_vertex_radiance_frag}});
  if (!program) return core::Status::internal(program.status().message());
  PrtShading s(std::move(program.value()));
  s.program_.use();
  glUniform1i(s.locTransfer_, 0);  // texture unit 0
  s.setLighting({glm::vec3(0.0f)});
  s.setCamera(glm::dmat4(1.0), glm::dmat4(1.0));
  return s;
}

PrtShading::PrtShading(Program program) : program_(std::move(program)) {
  locModel_ = program_.uniformLocation("uModel");
  locView_ = program_.uniformLocation("uView");
  locProjection_ = program_.uniformLocation("uProjection");
  locTransfer_ = program_.uniformLocation("uTransfer");
  locLighting_ = program_.uniformLocation("uLighting");
  locOutputScale_ = program_.uniformLocation("uOutputScale");
  locGroups_ = program_.uniformLocation("uGroups");
  locChannels_ = program_.uniformLocation("uChannels");
}

core::Status PrtShading::setLighting(const std::vector<glm::vec3>& radiance) {
  const std::size_t n = radiance.size();
  const int order = int(std::lround(std::sqrt(double(n))));
  if (n == 0 || std::size_t(order) * std::size_t(order) != n || order > kMaxPrtOrder)
    return core::Status::invalid("PRT lighting has " + std::to_string(n) +
                                 " coefficients; expected order² for an order in 1.." +
                                 std::to_string(kMaxPrtOrder));
  float packed[kMaxPrtOrder * kMaxPrtOrder * 3] = {};
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(radiance[i][c]))
        return core::Status::invalid("PRT lighting coefficient " + std::to_string(i) +
                                     " is not finite");
      packed[i * 3 + std::size_t(c)] = radiance[i][c];
    }
  }
  program_.use();
  glUniform3fv(locLighting_, kMaxPrtOrder * kMaxPrtOrder, packed);
  return core::Status::ok();
}

void PrtShading::setCamera(const glm::dmat4& view, const glm::dmat4& projection) {
  const glm::mat4 v(view), p(projection);
  program_.use();
  glUniformMatrix4fv(locView_, 1, GL_FALSE, glm::value_ptr(v));
  glUniformMatrix4fv(locProjection_, 1, GL_FALSE, glm::value_ptr(p));
}

void PrtShading::prepare(const PrtMeshBuffers& mesh, const glm::dmat4& model) const {
  const glm::mat4 m(model);
  const glm::vec3& s = mesh.outputScale();
  program_.use();
  glUniformMatrix4fv(locModel_, 1, GL_FALSE, glm::value_ptr(m));
  glUniform3f(locOutputScale_, s.x, s.y, s.z);
  glUniform1i(locGroups_, (mesh.order() * mesh.order() + 3) / 4);
  glUniform1i(locChannels_, mesh.channels());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, mesh.transferTexture());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glBindVertexArray(mesh.vertexArray());
}

void PrtShading::draw(const PrtMeshBuffers& mesh, const glm::dmat4& model) const {
  prepare(mesh, model);
  glDrawElements(GL_TRIANGLES, GLsizei(mesh.indexCount()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void PrtShading::drawPoints(const PrtMeshBuffers& mesh, const glm::dmat4& model) const {
  prepare(mesh, model);
  glDisable(GL_PROGRAM_POINT_SIZE);
  glPointSize(1.0f);
  glDrawArrays(GL_POINTS, 0, GLsizei(mesh.vertexCount()));
  glBindVertexArray(0);
}

}  // namespace penumbra::gl
