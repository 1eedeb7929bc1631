// Setting and restoring the fixed-function state around Penumbra's draws (draw_state.h).
#include <penumbra/gl/draw_state.h>

#include <epoxy/gl.h>

namespace penumbra::gl {
namespace {

void setCap(GLenum cap, bool on) {
  if (on)
    glEnable(cap);
  else
    glDisable(cap);
}

}  // namespace

void applyDrawState(const DrawState& s) {
  setCap(GL_DEPTH_TEST, s.depthTest);
  glDepthFunc(GL_LESS);
  glDepthMask(s.depthWrite ? GL_TRUE : GL_FALSE);
  setCap(GL_CULL_FACE, s.cullBackFaces);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  setCap(GL_BLEND, s.blend);
}

ScopedDrawState::ScopedDrawState(const DrawState& state) {
  GLboolean mask = GL_TRUE;
  depthTest_ = glIsEnabled(GL_DEPTH_TEST);
  glGetBooleanv(GL_DEPTH_WRITEMASK, &mask);
  depthMask_ = mask;
  cull_ = glIsEnabled(GL_CULL_FACE);
  blend_ = glIsEnabled(GL_BLEND);
  glGetIntegerv(GL_DEPTH_FUNC, &depthFunc_);
  glGetIntegerv(GL_CULL_FACE_MODE, &cullFace_);
  glGetIntegerv(GL_FRONT_FACE, &frontFace_);
  glGetIntegerv(GL_CURRENT_PROGRAM, &program_);
  glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vertexArray_);
  applyDrawState(state);
}

ScopedDrawState::~ScopedDrawState() {
  setCap(GL_DEPTH_TEST, depthTest_);
  glDepthFunc(GLenum(depthFunc_));
  glDepthMask(depthMask_ ? GL_TRUE : GL_FALSE);
  setCap(GL_CULL_FACE, cull_);
  glCullFace(GLenum(cullFace_));
  glFrontFace(GLenum(frontFace_));
  setCap(GL_BLEND, blend_);
  glUseProgram(GLuint(program_));
  glBindVertexArray(GLuint(vertexArray_));
}

}  // namespace penumbra::gl
