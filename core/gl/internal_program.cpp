// Compiles and links internal GLSL programs, turning driver logs into internal errors.
#include "core/gl/internal_program.h"

#include <cstring>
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
  // No fragment shader: the compatibility profile runs the fixed-function fragment stage (texture environments).
  GLuint fragment = fragment_source.empty() ? 0 : compile(name_, GL_FRAGMENT_SHADER, fragment_source);
  program_ = glCreateProgram();
  glAttachShader(program_, vertex);
  if (fragment != 0) glAttachShader(program_, fragment);
  glLinkProgram(program_);
  glDeleteShader(vertex);
  if (fragment != 0) glDeleteShader(fragment);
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

InternalProgram::Uniform& InternalProgram::uniform_entry(const char* name) const {
  auto found = uniforms_.find(std::string_view(name));
  if (found != uniforms_.end()) return found->second;
  Uniform entry;
  entry.location = glGetUniformLocation(program_, name);
  return uniforms_.emplace(name, entry).first->second;
}

int InternalProgram::uniform(const char* name) const { return uniform_entry(name).location; }

bool InternalProgram::unchanged(Uniform& entry, const float* values, std::size_t count) const {
  if (entry.location < 0) return true;  // removed by the compiler: nothing to set
  if (entry.value.size() == count && std::memcmp(entry.value.data(), values, count * sizeof(float)) == 0) return true;
  entry.value.assign(values, values + count);
  return false;
}

void InternalProgram::set_float(const char* name, float value) const {
  Uniform& entry = uniform_entry(name);
  if (!unchanged(entry, &value, 1)) glProgramUniform1f(program_, entry.location, value);
}

void InternalProgram::set_int(const char* name, int value) const {
  Uniform& entry = uniform_entry(name);
  const auto as_float = static_cast<float>(value);  // exact for the small integers (units, flags) we set
  if (!unchanged(entry, &as_float, 1)) glProgramUniform1i(program_, entry.location, value);
}

void InternalProgram::set_vectors(const char* name, int components, int count, const float* values) const {
  Uniform& entry = uniform_entry(name);
  if (unchanged(entry, values, static_cast<std::size_t>(components * count))) return;
  switch (components) {
    case 3: glProgramUniform3fv(program_, entry.location, count, values); break;
    case 4: glProgramUniform4fv(program_, entry.location, count, values); break;
    default: MPSHADE_UNREACHABLE("uniform vectors of 3 or 4 components");
  }
}

void InternalProgram::set_matrix(const char* name, const float* column_major) const {
  Uniform& entry = uniform_entry(name);
  if (!unchanged(entry, column_major, 16))
    glProgramUniformMatrix4fv(program_, entry.location, 1, GL_FALSE, column_major);
}

namespace {
// Never destroyed: the context's destructor empties it, and a context that is itself a static object may be
// destroyed after every other static of the process (a destroyed map would then be cleared).
std::map<std::string, std::unique_ptr<InternalProgram>>& shared_programs() {
  static auto* programs = new std::map<std::string, std::unique_ptr<InternalProgram>>;
  return *programs;
}
}  // namespace

const InternalProgram& shared_program(const std::string& name, const std::string& vertex_source,
                                      const std::string& fragment_source) {
  std::string key = vertex_source + '\0' + fragment_source;
  auto& programs = shared_programs();
  auto found = programs.find(key);
  if (found != programs.end()) return *found->second;
  return *programs.emplace(std::move(key), std::make_unique<InternalProgram>(name, vertex_source, fragment_source))
              .first->second;
}

void release_shared_programs() { shared_programs().clear(); }

LazyProgram::LazyProgram(std::string name, std::string vertex_source, std::string fragment_source)
    : name_(std::move(name)), vertex_source_(std::move(vertex_source)), fragment_source_(std::move(fragment_source)) {}

LazyProgram::~LazyProgram() = default;

const InternalProgram& LazyProgram::operator*() const {
  if (!program_) program_ = &shared_program(name_, vertex_source_, fragment_source_);
  return *program_;
}

}  // namespace mpshade::gl
