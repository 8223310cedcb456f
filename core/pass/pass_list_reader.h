// Reads the pass-list file form (pass_text.h, format_pass_list) back into runnable programs, so that a
// pass list written by `mpshade compile -o FILE.passes` (and edited by hand, which is how a driver engineer
// isolates a bug) can be run by `mpshade render --passes` and `mpshade triage --passes`.
//
// The reader accepts exactly what the writer writes: reading a list and writing it again gives the same
// text. Numbers are read as the writer's %.9g decimals, so a value read back is the binary32 value the GL
// executor uses, and within 1e-9 relative of the compiler's fp64 value. Everything is checked before a
// program is returned (counts in the header, table, variable, parameter and jump indices, stencil bits within
// the 8 the framebuffer has), so a malformed list is an error at its line and column, never a crash.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "core/pass/pass_text.h"

namespace mpshade::pass {

struct PassListError {
  int line = 0;    // 1-based
  int column = 0;  // 1-based
  std::string message;
};

std::variant<std::vector<RunnableProgram>, PassListError> read_pass_list(const std::string& text);

// Reads the file at `path`; an error is one complete line "PATH:LINE:COL: error: MESSAGE" (or
// "PATH: error: cannot read ..." when the file cannot be read).
std::variant<std::vector<RunnableProgram>, std::string> read_pass_list_file(const std::string& path);

}  // namespace mpshade::pass
