// GLSL program objects: compile and link from source strings with readable info logs.
// Every function here needs a current OpenGL 3.3+ core context (libepoxy resolves the calls).
#pragma once

#include <penumbra/core/status.h>

#include <string>
#include <vector>

namespace penumbra::gl {

// kCompute needs OpenGL 4.3 (or GL_ARB_compute_shader); a compute program links one compute stage.
enum class ShaderStage { kVertex, kFragment, kCompute };

struct ShaderSource {
  ShaderStage stage = ShaderStage::kVertex;
  std::string name;  // shown in messages, e.g. "irradiance_per_vertex.vert"
  std::string text;  // complete GLSL, starting with its #version line
};

// A linked program; move-only, deleted with its context current. Several sources of one stage
// are compiled as separate shader objects and linked together (desktop GL allows it), so a
// function library such as sh_irradiance_eval.frag can join either stage.
class Program {
 public:
  // Compile failures give "GL program '<name>': <stage> shader '<source name>' failed to compile:"
  // followed by the driver's log, each error line followed by the offending source line; link
  // failures give the link log. Both are invalid-input Statuses (the shader text is the input).
  static core::Expected<Program> link(const std::string& name,
                                      const std::vector<ShaderSource>& sources);

  Program(Program&& other) noexcept;
  Program& operator=(Program&& other) noexcept;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  ~Program();

  unsigned id() const { return id_; }
  const std::string& name() const { return name_; }
  void use() const;
  // Location of an active uniform, -1 when the linker dropped or never saw it.
  int uniformLocation(const char* uniform) const;

 private:
  Program() = default;
  unsigned id_ = 0;
  std::string name_;
};

}  // namespace penumbra::gl
