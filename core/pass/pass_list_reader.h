// Reads the pass-list file form (pass_text.h, format_pass_list) back into runnable programs, so that a
// pass list written by `mpshade compile -o FILE.passes` (and edited by hand, which is how a driver engineer
// isolates a bug) can be run by `mpshade render --passes` and `mpshade triage --passes`.
//
// The reader accepts exactly what the writer writes, for every target's passes (gl12's one-line passes, glsl's
// `shader` passes with their nodes and statements, combiners' `stages` passes with their units): reading a list
// and writing it again gives the same text. The file form's numbers are exact decimals of the compiler's
// binary64 values, so a list read back is the program compiled. Everything is checked before a program is
// returned (counts in the header, table, variable, parameter, register and jump indices, operands that are
// earlier nodes, arities, stencil bits within the 8 the framebuffer has, the depth test a pass's cover needs,
// at most 8 stages) and what a list may ask for is bounded (nesting, loop iterations, nodes, tree depth), so a
// malformed or hostile list is an error at its line and column, never a crash, a hang or an assertion of the
// executor or the pass simulator.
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
