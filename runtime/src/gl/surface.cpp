// Base-colour textures (sRGB, mipmapped) and the surface uniforms of surface_material.frag.
#include <penumbra/gl/surface.h>

#include <epoxy/gl.h>

#include <string>
#include <utility>
#include <vector>

namespace penumbra::gl {

core::Expected<BaseColorTexture> BaseColorTexture::create(int width, int height,
                                                          const std::uint8_t* srgba8) {
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  if (width < 1 || height < 1 || width > maxSize || height > maxSize || !srgba8)
    return core::Status::invalid("base-colour texture of " + std::to_string(width) + "×" +
                                 std::to_string(height) + " texels: empty or over the driver's " +
                                 std::to_string(maxSize));
  BaseColorTexture t;
  glGenTextures(1, &t.id_);
  glBindTexture(GL_TEXTURE_2D, t.id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // OpenGL's row 0 is t = 0; glTF's v = 0 is the image's top row, which is row 0 of srgba8 — so
  // uploading the rows as they are makes texture(uv) = image(u, v) with no flip.
  glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               srgba8);
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glBindTexture(GL_TEXTURE_2D, 0);
  if (glGetError() == GL_OUT_OF_MEMORY)
    return core::Status::internal("out of GPU memory uploading a base-colour texture");
  return t;
}

BaseColorTexture::BaseColorTexture(BaseColorTexture&& other) noexcept
    : id_(std::exchange(other.id_, 0u)) {}

BaseColorTexture& BaseColorTexture::operator=(BaseColorTexture&& other) noexcept {
  if (this != &other) {
    if (id_) glDeleteTextures(1, &id_);
    id_ = std::exchange(other.id_, 0u);
  }
  return *this;
}

BaseColorTexture::~BaseColorTexture() {
  if (id_) glDeleteTextures(1, &id_);
}

namespace detail {

void SurfaceUniforms::locate(unsigned program) {
  texture = glGetUniformLocation(program, "uBaseColorTexture");
  flags = glGetUniformLocation(program, "uSurfaceFlags");
  cutoff = glGetUniformLocation(program, "uAlphaCutoff");
  baseAlpha = glGetUniformLocation(program, "uBaseAlpha");
}

void SurfaceUniforms::apply(const Surface& s) const {
  const int f = (s.baseColorTexture ? 1 : 0) | (s.alpha == SurfaceAlpha::kMask ? 2 : 0) |
                (s.alpha == SurfaceAlpha::kBlend ? 4 : 0);
  glUniform1i(texture, 1);
  glUniform1i(flags, f);
  glUniform1f(cutoff, s.alphaCutoff);
  glUniform1f(baseAlpha, s.baseAlpha);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, s.baseColorTexture);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace detail
}  // namespace penumbra::gl
