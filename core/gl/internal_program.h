// A small GLSL program that mpshade uses internally (G-buffer rasterisation, and later the fixed pixel
// operations of the pass ISA). Its source is ours, so a compile or link failure is an internal error.
#pragma once

#include <memory>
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

// An internal program compiled on first use. An executor needs only the programs its passes use, and each
// compile costs milliseconds in llvmpipe; a conformance case is a short process that uses two or three.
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
  mutable std::unique_ptr<InternalProgram> program_;
};

}  // namespace mpshade::gl
