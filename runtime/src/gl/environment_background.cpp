// Environment map background pass: equirect or cube texture looked up along per-pixel view rays.
#include <penumbra/gl/environment_background.h>

#include "shader_sources.h"

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>

#include <string>
#include <utility>

namespace penumbra::gl {

core::Expected<EnvironmentBackground> EnvironmentBackground::create(
    const core::EnvironmentMap& env) {
  GLint maxSize = 0;
  const bool cube = env.kind == core::EnvironmentMap::Kind::kCube;
  glGetIntegerv(cube ? GL_MAX_CUBE_MAP_TEXTURE_SIZE : GL_MAX_TEXTURE_SIZE, &maxSize);
  const core::ImageRgb& first = cube ? env.faces[0] : env.equirect;
  if (first.empty()) return core::Status::invalid("environment map '" + env.source + "' is empty");
  if (first.width > maxSize || first.height > maxSize) {
    return core::Status::invalid("environment map '" + env.source + "' (" +
                                 std::to_string(first.width) + "x" + std::to_string(first.height) +
                                 ") exceeds the GL texture limit " + std::to_string(maxSize));
  }
  auto program = Program::link("environment background",
                               {{ShaderStage::kVertex, "environment_background.vert",
                                 shaders::k_environment_background_vert},
                                {ShaderStage::kFragment, "environment_background.frag",
                                 shaders::k_environment_background_frag}});
  if (!program) return core::Status::internal(program.status().message());
  EnvironmentBackground bg(std::move(program.value()));
  bg.width_ = first.width;
  bg.height_ = first.height;
  glGenTextures(1, &bg.texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  if (cube) {
    bg.mapping_ = 2;
    glBindTexture(GL_TEXTURE_CUBE_MAP, bg.texture_);
    for (int f = 0; f < 6; ++f) {
      const core::ImageRgb& face = env.faces[std::size_t(f)];
      if (face.width != first.width || face.height != first.width) {
        bg.release();
        return core::Status::invalid("cube map '" + env.source + "' has faces of unequal or " +
                                     "non-square size");
      }
      // Row 0 first: OpenGL's t = 0 is the first row, which environment.h defines as row 0.
      glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), 0, GL_RGB32F, face.width,
                   face.height, 0, GL_RGB, GL_FLOAT, face.rgb.data());
    }
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
  } else {
    const bool exr = env.mapping == core::EquirectMapping::kOpenExrLatLong;
    bg.mapping_ = exr ? 1 : 0;
    glBindTexture(GL_TEXTURE_2D, bg.texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, first.width, first.height, 0, GL_RGB, GL_FLOAT,
                 first.rgb.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    // three.js maps wrap in azimuth; OpenEXR's duplicate their seam column, so they clamp.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, exr ? GL_CLAMP_TO_EDGE : GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  if (glGetError() == GL_OUT_OF_MEMORY) {
    bg.release();
    return core::Status::internal("out of GPU memory uploading environment '" + env.source + "'");
  }
  glGenVertexArrays(1, &bg.vao_);
  return bg;
}

EnvironmentBackground::EnvironmentBackground(Program program) : program_(std::move(program)) {}

EnvironmentBackground::EnvironmentBackground(EnvironmentBackground&& other) noexcept
    : program_(std::move(other.program_)) {
  texture_ = std::exchange(other.texture_, 0u);
  vao_ = std::exchange(other.vao_, 0u);
  mapping_ = other.mapping_;
  width_ = other.width_;
  height_ = other.height_;
}

EnvironmentBackground& EnvironmentBackground::operator=(EnvironmentBackground&& other) noexcept {
  if (this != &other) {
    release();
    program_ = std::move(other.program_);
    texture_ = std::exchange(other.texture_, 0u);
    vao_ = std::exchange(other.vao_, 0u);
    mapping_ = other.mapping_;
    width_ = other.width_;
    height_ = other.height_;
  }
  return *this;
}

EnvironmentBackground::~EnvironmentBackground() { release(); }

void EnvironmentBackground::release() {
  if (texture_) glDeleteTextures(1, &texture_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  texture_ = vao_ = 0;
}

void EnvironmentBackground::draw(const glm::dmat4& view, const glm::dmat4& projection,
                                 const glm::dmat3& rotation, float scale) const {
  const glm::dmat4 viewRotation{glm::dmat3(view)};
  const glm::mat4 rayFromNdc(glm::inverse(projection * viewRotation));
  const glm::mat3 r(rotation);
  program_.use();
  glUniformMatrix4fv(program_.uniformLocation("uRayFromNdc"), 1, GL_FALSE,
                     glm::value_ptr(rayFromNdc));
  glUniformMatrix3fv(program_.uniformLocation("uEnvRotation"), 1, GL_FALSE, glm::value_ptr(r));
  glUniform1i(program_.uniformLocation("uMapping"), mapping_);
  glUniform2f(program_.uniformLocation("uEquirectSize"), float(width_), float(height_));
  glUniform1f(program_.uniformLocation("uScale"), scale);
  glUniform1i(program_.uniformLocation("uEquirect"), 0);
  glUniform1i(program_.uniformLocation("uCube"), 1);
  const bool cube = mapping_ == 2;
  glActiveTexture(cube ? GL_TEXTURE1 : GL_TEXTURE0);
  glBindTexture(cube ? GL_TEXTURE_CUBE_MAP : GL_TEXTURE_2D, texture_);
  if (cube) glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace penumbra::gl
