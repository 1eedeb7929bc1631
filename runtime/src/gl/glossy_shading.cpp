// Glossy PRT program (Sloan, Kautz & Snyder 2002 §6; Sloan, Hall, Hart & Snyder 2003):
// glossy_transfer.vert linked with prt_transfer.glsl for the diffuse term, vertex_radiance.frag
// and surface_material.frag.
#include <penumbra/core/sh.h>
#include <penumbra/gl/glossy_shading.h>

#include "shader_sources.h"

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <string>
#include <utility>

namespace penumbra::gl {

namespace {
// Texture units: 0 the diffuse transfer (prt_transfer.glsl), 1 the base colour (surface.h).
constexpr int kVertexUnit = 2, kFrameUnit = 3;
}  // namespace

core::Expected<GlossyShading> GlossyShading::create() {
  auto program = Program::link(
      "glossy transfer",
      {{ShaderStage::kVertex, "glossy_transfer.vert", shaders::k_glossy_transfer_vert},
       {ShaderStage::kVertex, "penumbra/gl/prt_transfer.glsl",
        std::string("#version 330 core\n") + shaders::k_prt_transfer_glsl},
       {ShaderStage::kFragment, "vertex_radiance.frag", shaders::k_vertex_radiance_frag},
       {ShaderStage::kFragment, "surface_material.frag", shaders::k_surface_material_frag}});
  if (!program) return core::Status::internal(program.status().message());
  const GLuint id = program->id();
  const GLuint blockIndex = glGetUniformBlockIndex(id, "PenumbraPrtLighting");
  if (blockIndex == GL_INVALID_INDEX)
    return core::Status::internal("glossy transfer: no uniform block PenumbraPrtLighting");
  glUniformBlockBinding(id, blockIndex, 0);
  GlossyShading s(std::move(program.value()));
  s.program_.use();
  glUniform1i(s.program_.uniformLocation("penumbraTransfer"), 0);
  glUniform1i(s.program_.uniformLocation("uGlossyVertex"), kVertexUnit);
  glUniform1i(s.program_.uniformLocation("uGlossyFrame"), kFrameUnit);
  glGenBuffers(1, &s.block_);
  glBindBuffer(GL_UNIFORM_BUFFER, s.block_);
  glBufferData(GL_UNIFORM_BUFFER, sizeof(PrtLightingBlock), nullptr, GL_DYNAMIC_DRAW);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  s.setCamera(glm::dmat4(1.0), glm::dmat4(1.0), glm::dvec3(0.0));
  return s;
}

GlossyShading::GlossyShading(Program program) : program_(std::move(program)) {
  locModel_ = program_.uniformLocation("uModel");
  locView_ = program_.uniformLocation("uView");
  locProjection_ = program_.uniformLocation("uProjection");
  locNormal_ = program_.uniformLocation("uNormalMatrix");
  locBake_ = program_.uniformLocation("uBakeFromWorld");
  locEye_ = program_.uniformLocation("uEye");
  locOrder_ = program_.uniformLocation("uGlossyOrder");
  locMode_ = program_.uniformLocation("uGlossyMode");
  locVectors_ = program_.uniformLocation("uGlossyVectors");
  locLobe_ = program_.uniformLocation("uLobe");
  locSpecular_ = program_.uniformLocation("uSpecular");
  locDiffuse_ = program_.uniformLocation("uDiffuse");
  surfaceUniforms_.locate(program_.id());
}

GlossyShading::GlossyShading(GlossyShading&& other) noexcept : program_(std::move(other.program_)) {
  take(other);
}

GlossyShading& GlossyShading::operator=(GlossyShading&& other) noexcept {
  if (this != &other) {
    release();
    program_ = std::move(other.program_);
    take(other);
  }
  return *this;
}

void GlossyShading::take(GlossyShading& other) {
  locModel_ = other.locModel_;
  locView_ = other.locView_;
  locProjection_ = other.locProjection_;
  locNormal_ = other.locNormal_;
  locBake_ = other.locBake_;
  locEye_ = other.locEye_;
  locOrder_ = other.locOrder_;
  locMode_ = other.locMode_;
  locVectors_ = other.locVectors_;
  locLobe_ = other.locLobe_;
  locSpecular_ = other.locSpecular_;
  locDiffuse_ = other.locDiffuse_;
  surfaceUniforms_ = other.surfaceUniforms_;
  surface_ = other.surface_;
  block_ = std::exchange(other.block_, 0u);
  lighting_ = other.lighting_;
  for (int l = 0; l < 8; ++l) lobe_[l] = other.lobe_[l];
  specular_ = other.specular_;
}

GlossyShading::~GlossyShading() { release(); }

void GlossyShading::release() {
  if (block_) glDeleteBuffers(1, &block_);
  block_ = 0;
}

void GlossyShading::setCamera(const glm::dmat4& view, const glm::dmat4& projection,
                              const glm::dvec3& eye) {
  const glm::mat4 v(view), p(projection);
  const glm::vec3 e(eye);
  program_.use();
  glUniformMatrix4fv(locView_, 1, GL_FALSE, glm::value_ptr(v));
  glUniformMatrix4fv(locProjection_, 1, GL_FALSE, glm::value_ptr(p));
  glUniform3fv(locEye_, 1, glm::value_ptr(e));
}

core::Status GlossyShading::setLighting(const std::vector<glm::vec3>& radiance) {
  const std::size_t n = radiance.size();
  const int order = int(std::lround(std::sqrt(double(n))));
  if (n == 0 || std::size_t(order) * std::size_t(order) != n || order > core::kMaxShOrder)
    return core::Status::invalid("glossy lighting has " + std::to_string(n) +
                                 " coefficients; expected order² for an order in 1..8");
  for (std::size_t i = 0; i < 64; ++i)
    for (int c = 0; c < 4; ++c) {
      const float x = i < n && c < 3 ? radiance[i][c] : 0.0f;
      if (!std::isfinite(x)) return core::Status::invalid("glossy lighting is not finite");
      lighting_.lighting[i][c] = x;
    }
  return core::Status::ok();
}

core::Status GlossyShading::setMaterial(const std::vector<double>& lobe,
                                        const glm::vec3& specular) {
  if (lobe.empty() || lobe.size() > 8)
    return core::Status::invalid("glossy lobe has " + std::to_string(lobe.size()) +
                                 " bands, expected 1..8");
  for (std::size_t l = 0; l < 8; ++l) {
    const double x = l < lobe.size() ? lobe[l] : 0.0;
    if (!std::isfinite(x)) return core::Status::invalid("glossy lobe is not finite");
    lobe_[l] = float(x);
  }
  specular_ = specular;
  return core::Status::ok();
}

void GlossyShading::prepare(const GlossyMeshBuffers& mesh, const glm::dmat4& model,
                            const glm::dmat3& bakeFromWorld, const PrtMeshBuffers* diffuse) {
  const glm::mat4 m(model);
  const glm::mat3 normal(glm::transpose(glm::inverse(glm::dmat3(model))));
  const glm::mat3 bake(bakeFromWorld);
  program_.use();
  glUniformMatrix4fv(locModel_, 1, GL_FALSE, glm::value_ptr(m));
  glUniformMatrix3fv(locNormal_, 1, GL_FALSE, glm::value_ptr(normal));
  glUniformMatrix3fv(locBake_, 1, GL_FALSE, glm::value_ptr(bake));
  glUniform1i(locOrder_, mesh.order());
  glUniform1i(locMode_, mesh.storage() == runtime::GlossyStorage::kCpca ? 1 : 0);
  glUniform1i(locVectors_, mesh.vectors());
  glUniform1fv(locLobe_, 8, lobe_);
  glUniform3fv(locSpecular_, 1, glm::value_ptr(specular_));
  glUniform1i(locDiffuse_, diffuse ? 1 : 0);
  if (diffuse) {
    const glm::vec3& s = diffuse->outputScale();
    lighting_.outputScale[0] = s.x;
    lighting_.outputScale[1] = s.y;
    lighting_.outputScale[2] = s.z;
    lighting_.layout[0] = (diffuse->order() * diffuse->order() + 3) / 4;
    lighting_.layout[1] = diffuse->channels();
  }
  glBindBuffer(GL_UNIFORM_BUFFER, block_);
  glBufferSubData(GL_UNIFORM_BUFFER, 0, sizeof(PrtLightingBlock), &lighting_);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, block_);
  surfaceUniforms_.apply(surface_);
  glActiveTexture(GL_TEXTURE0 + kVertexUnit);
  glBindTexture(GL_TEXTURE_BUFFER, mesh.vertexTexture());
  glActiveTexture(GL_TEXTURE0 + kFrameUnit);
  glBindTexture(GL_TEXTURE_BUFFER, mesh.frameTexture());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, diffuse ? diffuse->transferTexture() : 0);
  glBindVertexArray(mesh.vertexArray());
}

void GlossyShading::draw(const GlossyMeshBuffers& mesh, const glm::dmat4& model,
                         const glm::dmat3& bakeFromWorld, const PrtMeshBuffers* diffuse) {
  prepare(mesh, model, bakeFromWorld, diffuse);
  glDrawElements(GL_TRIANGLES, GLsizei(mesh.indexCount()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void GlossyShading::drawPoints(const GlossyMeshBuffers& mesh, const glm::dmat4& model,
                               const glm::dmat3& bakeFromWorld, const PrtMeshBuffers* diffuse) {
  prepare(mesh, model, bakeFromWorld, diffuse);
  glDisable(GL_PROGRAM_POINT_SIZE);
  glPointSize(1.0f);
  glDrawArrays(GL_POINTS, 0, GLsizei(mesh.vertexCount()));
  glBindVertexArray(0);
}

}  // namespace penumbra::gl
