// The stable, diffable text form of a pass list: one line per pass, every piece of GL state spelled out.
//
// This is the output of `mpshade compile` and the format of the golden files that pin the compiler's
// output, so it changes only deliberately: numbers print with up to 9 significant digits (%.9g), matrices
// as `identity` or `[r0; r1; r2; r3]`, disabled state as `off`, names of textures in double quotes (with \",
// \\ and \n escaped). Every pass kind of every target prints: gl12's one line per pass, and the `stages` of
// target combiners and the `shader` of target glsl followed by lines of their own (their units; their nodes
// and statements), indented.
#pragma once

#include <string>
#include <vector>

#include "core/pass/pass.h"

namespace mpshade::pass {

// The header line, the lookup tables and then one line per pass.
std::string format_pass_program(const PassProgram& program);
// One pass, without its index or trailing newline.
std::string format_pass(const Pass& pass);
// A pass state as `blend=… mask=… stencil=… alpha=… depth=…`.
std::string format_pass_state(const PassState& state);

// A program with the values its hidden parameters have: what a pass-list file (`mpshade compile -o
// FILE.passes`) holds, enough to run it without its shader.
struct RunnableProgram {
  PassProgram program;
  std::vector<Colour> hidden_parameters;  // values of ConstantColour::parameter_slot / bias_parameter_slot
};

// The names the text uses for GL state and the operations of shader and stages passes (the reader matches them).
const char* name(BlendEquation equation);
const char* name(BlendFactor factor);
const char* name(Comparison comparison);
const char* name(StencilOperation operation);
const char* name(FragmentOperation operation);
const char* name(CombineFunction function);
const char* name(CombineSource source);
// The arguments a texture-environment function reads (1, 2 or 3), the ones a stage line prints.
int argument_count(CombineFunction function);
// `text` in double quotes, with '"', '\\' and newline escaped as \", \\ and \n.
std::string quoted(const std::string& text);

// The pass-list file form: format_pass_program's text with, after each `table` line, its entries (one line
// per channel: `  red V0 V1 …`, then green, blue, alpha) and, after the tables, one `parameter N (r g b a)`
// line per hidden parameter. Its numbers print exactly, as the shortest decimal that reads back as the same
// binary64 (the listing's %.9g could move a value across a binary32 rounding boundary), so a list read back
// is the program compiled. Programs applied in turn to one object follow each other, each from its
// header. pass_list_reader.h reads it back; writing what it read gives the same text.
std::string format_pass_list(const std::vector<RunnableProgram>& programs);

}  // namespace mpshade::pass
