// Compiles and links internal GLSL programs, turning driver logs into internal errors.
#include "core/gl/internal_program.h"

#include <vector>

#include "core/gl/gl_api.h"
#include "core/support/internal_error.h"

namespace mpshade::gl {

namespace {
std::string shader_log(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<size_t>(length) + 1);
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return log.data();
}

GLuint compile(const std::string& name, GLenum stage, const std::string& source) {
  GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  MPSHADE_ASSERT(ok, "internal program '" + name + "' " + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                         " shader does not compile: " + shader_log(shader));
  return shader;
}
}  // namespace

InternalProgram::InternalProgram(std::string name, const std::string& vertex_source, const std::string& fragment_source)
    : name_(std::move(name)) {
  GLuint vertex = compile(name_, GL_VERTEX_SHADER, vertex_source);
  GLuint fragment = compile(name_, GL_FRAGMENT_SHADER, fragment_source);
  program_ = glCreateProgram();
  glAttachShader(program_, vertex);
  glAttachShader(program_, fragment);
  glLinkProgram(program_);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program_, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<size_t>(length) + 1);
    glGetProgramInfoLog(program_, length, nullptr, log.data());
    MPSHADE_ASSERT(ok, "internal program '" + name_ + "' does not link: " + log.data());
  }
}

InternalProgram::~InternalProgram() { glDeleteProgram(program_); }

void InternalProgram::use() const { glUseProgram(program_); }

int InternalProgram::uniform(const char* name) const { return glGetUniformLocation(program_, name); }

LazyProgram::LazyProgram(std::string name, std::string vertex_source, std::string fragment_source)
    : name_(std::move(name)), vertex_source_(std::move(vertex_source)), fragment_source_(std::move(fragment_source)) {}

LazyProgram::~LazyProgram() = default;

const InternalProgram& LazyProgram::operator*() const {
  if (!program_) program_ = std::make_unique<InternalProgram>(name_, vertex_source_, fragment_source_);
  return *program_;
}

}  // namespace mpshade::gl
