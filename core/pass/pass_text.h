// The stable, diffable text form of a pass list: one line per pass, every piece of GL state spelled out.
//
// This is the output of `mpshade compile` and the format of the golden files that pin the compiler's
// output, so it changes only deliberately: numbers print with up to 9 significant digits (%.9g), matrices
// as `identity` or `[r0; r1; r2; r3]`, disabled state as `off`.
#pragma once

#include <string>

#include "core/pass/pass.h"

namespace mpshade::pass {

// The header line, the lookup tables and then one line per pass.
std::string format_pass_program(const PassProgram& program);
// One pass, without its index or trailing newline.
std::string format_pass(const Pass& pass);
// A pass state as `blend=… mask=… stencil=… alpha=… depth=…`.
std::string format_pass_state(const PassState& state);

}  // namespace mpshade::pass
