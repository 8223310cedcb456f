// A small GLSL program that mpshade uses internally (G-buffer rasterisation, the fixed pixel operations and fragment
// sources of the pass ISA). Its source is ours, so a compile or link failure is an internal error.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mpshade::gl {

class InternalProgram {
 public:
  // Compiles and links; `name` identifies the program in error messages. An empty `fragment_source` links the
  // vertex shader alone, for the fixed-function fragment stage.
  InternalProgram(std::string name, const std::string& vertex_source, const std::string& fragment_source);
  ~InternalProgram();
  InternalProgram(const InternalProgram&) = delete;
  InternalProgram& operator=(const InternalProgram&) = delete;

  void use() const;
  // Location of a uniform (looked up once); -1 when the compiler removed it as unused.
  int uniform(const char* name) const;
  unsigned id() const { return program_; }

  // Set uniforms of this program (it need not be current), skipping the GL call when the program already holds
  // exactly these values: uniforms are program state, kept across draws, frames and executors.
  void set_float(const char* name, float value) const;
  void set_int(const char* name, int value) const;
  void set_vectors(const char* name, int components, int count,
                   const float* values) const;  // vec3/vec4 arrays
  void set_matrix(const char* name, const float* column_major) const;

 private:
  struct Uniform {
    int location = -1;
    std::vector<float> value;  // the last value set through this object (empty: unknown)
  };
  Uniform& uniform_entry(const char* name) const;
  bool unchanged(Uniform& entry, const float* values, std::size_t count) const;

  std::string name_;
  unsigned program_ = 0;
  mutable std::map<std::string, Uniform, std::less<>> uniforms_;
};

// An internal program compiled on first use and then shared by every executor of the process (compiled once per
// context: each compile and each of llvmpipe's JIT variants costs milliseconds, and a conformance run renders
// thousands of cases in one process). Released with the OffscreenContext.
class LazyProgram {
 public:
  LazyProgram(std::string name, std::string vertex_source, std::string fragment_source);
  ~LazyProgram();
  LazyProgram(const LazyProgram&) = delete;
  LazyProgram& operator=(const LazyProgram&) = delete;

  const InternalProgram& operator*() const;
  const InternalProgram* operator->() const { return &**this; }

 private:
  std::string name_, vertex_source_, fragment_source_;
  mutable const InternalProgram* program_ = nullptr;
};

// The process's program of these sources, compiled on first request.
const InternalProgram& shared_program(const std::string& name, const std::string& vertex_source,
                                      const std::string& fragment_source);
// Deletes every shared program (the context that owns them is going away).
void release_shared_programs();

}  // namespace mpshade::gl
