// A small GLSL program that mpshade uses internally (G-buffer rasterisation, and later the fixed pixel
// operations of the pass ISA). Its source is ours, so a compile or link failure is an internal error.
#pragma once

#include <string>

namespace mpshade::gl {

class InternalProgram {
 public:
  // Compiles and links; `name` identifies the program in error messages.
  InternalProgram(std::string name, const std::string& vertex_source, const std::string& fragment_source);
  ~InternalProgram();
  InternalProgram(const InternalProgram&) = delete;
  InternalProgram& operator=(const InternalProgram&) = delete;

  void use() const;
  // Location of a uniform; -1 when the compiler removed it as unused.
  int uniform(const char* name) const;
  unsigned id() const { return program_; }

 private:
  std::string name_;
  unsigned program_ = 0;
};

}  // namespace mpshade::gl
