// The fixed-function state Penumbra's programs are drawn with. The shading classes (PrtShading,
// VertexColorShading, IrradianceShading, EnvironmentBackground) bind only their program, vertex
// array and textures: the depth, cull and blend state is the caller's, so an engine can draw PRT
// inside its own passes. ScopedDrawState sets a DrawState and puts the previous one back.
// Needs a current OpenGL 3.3+ core context.
#pragma once

namespace penumbra::gl {

struct DrawState {
  bool depthTest = true;  // GL_LESS
  bool depthWrite = true;
  bool cullBackFaces = false;  // counter-clockwise front faces (glTF, packs)
  bool blend = false;
};

// What opaque scene geometry takes (the defaults) and what a background pass takes.
inline constexpr DrawState kOpaqueState{};
inline constexpr DrawState kBackgroundState{false, false, false, false};

// Saves depth test/function/mask, culling (enable, face, front face), blending, the bound program
// and vertex array; applies `state`; restores everything on destruction.
class ScopedDrawState {
 public:
  explicit ScopedDrawState(const DrawState& state);
  ~ScopedDrawState();
  ScopedDrawState(const ScopedDrawState&) = delete;
  ScopedDrawState& operator=(const ScopedDrawState&) = delete;

 private:
  unsigned char depthTest_ = 0, depthMask_ = 0, cull_ = 0, blend_ = 0;
  int depthFunc_ = 0, cullFace_ = 0, frontFace_ = 0, program_ = 0, vertexArray_ = 0;
};

// Applies `state` without saving anything (for code that owns the whole context, e.g. tests).
void applyDrawState(const DrawState& state);

}  // namespace penumbra::gl
