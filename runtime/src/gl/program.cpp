// GLSL program compile/link wrapper (OpenGL 3.3 core, glCompileShader / glLinkProgram info logs).
#include <penumbra/gl/program.h>

#include <epoxy/gl.h>

#include <cctype>
#include <cstdlib>
#include <sstream>
#include <utility>

namespace penumbra::gl {
namespace {

const char* stageName(ShaderStage s) {
  return s == ShaderStage::kVertex     ? "vertex"
         : s == ShaderStage::kFragment ? "fragment"
                                       : "compute";
}

GLenum stageEnum(ShaderStage s) {
  return s == ShaderStage::kVertex     ? GL_VERTEX_SHADER
         : s == ShaderStage::kFragment ? GL_FRAGMENT_SHADER
                                       : GL_COMPUTE_SHADER;
}

std::string shaderLog(GLuint shader) {
  GLint len = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
  std::string log(len > 0 ? std::size_t(len) : 0, '\0');
  if (len > 0) glGetShaderInfoLog(shader, len, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

std::string programLog(GLuint program) {
  GLint len = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
  std::string log(len > 0 ? std::size_t(len) : 0, '\0');
  if (len > 0) glGetProgramInfoLog(program, len, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

// Line number of a driver log line: Mesa writes "0:12(5): error", NVIDIA "0(12) : error",
// AMD "ERROR: 0:12: ..."; 0 when none is recognised.
int logLineNumber(const std::string& line) {
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    if (line[i] != '0' || (i > 0 && std::isalnum(static_cast<unsigned char>(line[i - 1]))))
      continue;
    const char sep = line[i + 1];
    if (sep != ':' && sep != '(') continue;
    char* end = nullptr;
    const long n = std::strtol(line.c_str() + i + 2, &end, 10);
    if (end != line.c_str() + i + 2 && n > 0) return int(n);
  }
  return 0;
}

// The log with the quoted source line under each error line that names one.
std::string annotate(const std::string& log, const std::string& text) {
  std::vector<std::string> source;
  {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) source.push_back(l);
  }
  std::ostringstream out;
  std::istringstream in(log);
  for (std::string l; std::getline(in, l);) {
    out << "\n  " << l;
    const int n = logLineNumber(l);
    if (n > 0 && std::size_t(n) <= source.size()) {
      out << "\n    line " << n << ": " << source[std::size_t(n) - 1];
    }
  }
  return out.str();
}

}  // namespace

core::Expected<Program> Program::link(const std::string& name,
                                      const std::vector<ShaderSource>& sources) {
  std::vector<GLuint> shaders;
  auto cleanup = [&shaders]() {
    for (GLuint s : shaders) glDeleteShader(s);
  };
  for (const ShaderSource& src : sources) {
    const GLuint s = glCreateShader(stageEnum(src.stage));
    if (s == 0) {
      cleanup();
      return core::Status::internal("GL program '" + name + "': glCreateShader failed (is a GL " +
                                    "context current?)");
    }
    shaders.push_back(s);
    const char* text = src.text.c_str();
    const GLint len = GLint(src.text.size());
    glShaderSource(s, 1, &text, &len);
    glCompileShader(s);
    GLint ok = GL_FALSE;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      const std::string log = shaderLog(s);
      cleanup();
      return core::Status::invalid(
          "GL program '" + name + "': " + stageName(src.stage) + " shader '" + src.name +
          "' failed to compile:" + annotate(log.empty() ? "(empty info log)" : log, src.text));
    }
  }
  const GLuint program = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(program, s);
  glLinkProgram(program);
  for (GLuint s : shaders) glDetachShader(program, s);
  cleanup();
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = programLog(program);
    glDeleteProgram(program);
    std::string names;
    for (const ShaderSource& src : sources) names += (names.empty() ? "" : ", ") + src.name;
    return core::Status::invalid("GL program '" + name + "' (" + names + ") failed to link:\n  " +
                                 (log.empty() ? "(empty info log)" : log));
  }
  Program out;
  out.id_ = program;
  out.name_ = name;
  return out;
}

Program::Program(Program&& other) noexcept
    : id_(std::exchange(other.id_, 0u)), name_(std::move(other.name_)) {}

Program& Program::operator=(Program&& other) noexcept {
  if (this != &other) {
    if (id_) glDeleteProgram(id_);
    id_ = std::exchange(other.id_, 0u);
    name_ = std::move(other.name_);
  }
  return *this;
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

void Program::use() const { glUseProgram(id_); }

int Program::uniformLocation(const char* uniform) const {
  return glGetUniformLocation(id_, uniform);
}

}  // namespace penumbra::gl
