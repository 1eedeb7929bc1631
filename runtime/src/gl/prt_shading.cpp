// SH PRT vertex program B = scale · Σ L_i T_i (Sloan, Kautz & Snyder 2002): prt_transfer.glsl's
// function linked into prt_transfer.vert, lighting in a std140 uniform block, transfer from a
// buffer texture.
#include <penumbra/gl/prt_shading.h>

#include "shader_sources.h"

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <string>
#include <utility>

namespace penumbra::gl {

const char* prtTransferGlsl() { return shaders::k_prt_transfer_glsl; }

core::Expected<PrtShading> PrtShading::create() {
  auto program = Program::link(
      "prt transfer",
      {{ShaderStage::kVertex, "prt_transfer.vert", shaders::k_prt_transfer_vert},
       {ShaderStage::kVertex, "penumbra/gl/prt_transfer.glsl",
        std::string("#version 330 core\n") + shaders::k_prt_transfer_glsl},
       {ShaderStage::kFragment, "vertex_radiance.frag", shaders::k_vertex_radiance_frag},
       {ShaderStage::kFragment, "surface_material.frag", shaders::k_surface_material_frag}});
  if (!program) return core::Status::internal(program.status().message());
  const GLuint id = program->id();
  const GLuint blockIndex = glGetUniformBlockIndex(id, "PenumbraPrtLighting");
  if (blockIndex == GL_INVALID_INDEX)
    return core::Status::internal("prt transfer: no uniform block PenumbraPrtLighting");
  glUniformBlockBinding(id, blockIndex, 0);
  PrtShading s(std::move(program.value()));
  s.program_.use();
  glUniform1i(s.program_.uniformLocation("penumbraTransfer"), 0);  // texture unit 0
  glGenBuffers(1, &s.block_);
  glBindBuffer(GL_UNIFORM_BUFFER, s.block_);
  glBufferData(GL_UNIFORM_BUFFER, sizeof(PrtLightingBlock), nullptr, GL_DYNAMIC_DRAW);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  s.setCamera(glm::dmat4(1.0), glm::dmat4(1.0));
  return s;
}

PrtShading::PrtShading(Program program) : program_(std::move(program)) {
  locModel_ = program_.uniformLocation("uModel");
  locView_ = program_.uniformLocation("uView");
  locProjection_ = program_.uniformLocation("uProjection");
  surfaceUniforms_.locate(program_.id());
}

PrtShading::PrtShading(PrtShading&& other) noexcept : program_(std::move(other.program_)) {
  locModel_ = other.locModel_;
  locView_ = other.locView_;
  locProjection_ = other.locProjection_;
  surfaceUniforms_ = other.surfaceUniforms_;
  surface_ = other.surface_;
  block_ = std::exchange(other.block_, 0u);
  lighting_ = other.lighting_;
}

PrtShading& PrtShading::operator=(PrtShading&& other) noexcept {
  if (this != &other) {
    release();
    program_ = std::move(other.program_);
    locModel_ = other.locModel_;
    locView_ = other.locView_;
    locProjection_ = other.locProjection_;
    surfaceUniforms_ = other.surfaceUniforms_;
    surface_ = other.surface_;
    block_ = std::exchange(other.block_, 0u);
    lighting_ = other.lighting_;
  }
  return *this;
}

PrtShading::~PrtShading() { release(); }

void PrtShading::release() {
  if (block_) glDeleteBuffers(1, &block_);
  block_ = 0;
}

core::Status PrtShading::setLighting(const std::vector<glm::vec3>& radiance) {
  const std::size_t n = radiance.size();
  const int order = int(std::lround(std::sqrt(double(n))));
  if (n == 0 || std::size_t(order) * std::size_t(order) != n || order > core::kMaxShOrder)
    return core::Status::invalid("PRT lighting has " + std::to_string(n) +
                                 " coefficients; expected order² for an order in 1.." +
                                 std::to_string(core::kMaxShOrder));
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(radiance[i][c]))
        return core::Status::invalid("PRT lighting coefficient " + std::to_string(i) +
                                     " is not finite");
  for (std::size_t i = 0; i < 64; ++i)
    for (int c = 0; c < 4; ++c) lighting_.lighting[i][c] = i < n && c < 3 ? radiance[i][c] : 0.0f;
  return core::Status::ok();
}

void PrtShading::setCamera(const glm::dmat4& view, const glm::dmat4& projection) {
  const glm::mat4 v(view), p(projection);
  program_.use();
  glUniformMatrix4fv(locView_, 1, GL_FALSE, glm::value_ptr(v));
  glUniformMatrix4fv(locProjection_, 1, GL_FALSE, glm::value_ptr(p));
}

void PrtShading::prepare(const PrtMeshBuffers& mesh, const glm::dmat4& model) {
  const glm::mat4 m(model);
  const glm::vec3& s = mesh.outputScale();
  lighting_.outputScale[0] = s.x;
  lighting_.outputScale[1] = s.y;
  lighting_.outputScale[2] = s.z;
  lighting_.layout[0] = (mesh.order() * mesh.order() + 3) / 4;
  lighting_.layout[1] = mesh.channels();
  program_.use();
  glUniformMatrix4fv(locModel_, 1, GL_FALSE, glm::value_ptr(m));
  glBindBuffer(GL_UNIFORM_BUFFER, block_);
  glBufferSubData(GL_UNIFORM_BUFFER, 0, sizeof(PrtLightingBlock), &lighting_);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, block_);
  surfaceUniforms_.apply(surface_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, mesh.transferTexture());
  glBindVertexArray(mesh.vertexArray());
}

void PrtShading::draw(const PrtMeshBuffers& mesh, const glm::dmat4& model) {
  prepare(mesh, model);
  glDrawElements(GL_TRIANGLES, GLsizei(mesh.indexCount()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void PrtShading::drawPoints(const PrtMeshBuffers& mesh, const glm::dmat4& model) {
  prepare(mesh, model);
  glDisable(GL_PROGRAM_POINT_SIZE);
  glPointSize(1.0f);
  glDrawArrays(GL_POINTS, 0, GLsizei(mesh.vertexCount()));
  glBindVertexArray(0);
}

}  // namespace penumbra::gl
