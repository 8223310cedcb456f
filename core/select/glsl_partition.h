// Target glsl under resource limits (`--limits`): what one fragment program costs in instructions, texture units
// and temporaries, and the partition of a program that exceeds a limit into several passes through texture
// intermediates, as RDS does (Chan, Ng, Sen, Proudfoot, Hanrahan 2002; MRDS: Foley, Houston, Hanrahan 2004; Mio:
// Riffel, Lefohn, Vidimce, Leone, Owens 2004). The counts are defined in core/select/README.md ("glsl limits").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/pass/pass.h"
#include "core/select/program_limits.h"

namespace mpshade::select {

// What the count of a lighting node assumes about the scene: the number of direct (distant and point) lights a
// term over "every light" sums; nullopt (mpshade compile, which knows no scene) counts one.
struct ResourceContext {
  std::optional<int> direct_lights;
};

struct ProgramResources {
  int instructions = 0;
  int textures = 0;     // distinct texture units read
  int temporaries = 0;  // registers live at once
  friend bool operator==(const ProgramResources&, const ProgramResources&) = default;
};

// The instructions one node costs (README "glsl limits": a constant 0, an operation 1, a texture read 1, a
// lookup 5, a diffuse term 3 + 7 per light, …).
int node_instructions(const pass::FragmentNode& node, const ResourceContext& context);

// What `program` costs as one pass: its nodes' and statements' instructions (plus one for reading the incoming
// framebuffer), the distinct texture units it reads (images by name, lookup tables, texture variables, and the
// framebuffer copy when it reads the incoming framebuffer), and the most registers live at once (the
// Sethi–Ullman need of the tree being evaluated plus the saved registers live across it).
ProgramResources measure_program(const pass::FragmentProgram& program, const ResourceContext& context);

// The first limit `resources` exceed, as "instructions=12 over the limit instructions=8"; empty when they fit.
std::string exceeded_limit(const ProgramResources& resources, const ProgramLimits& limits);

struct PartitionedProgram {
  std::vector<pass::Pass> passes;  // ShaderPasses, the CopyTexturePasses that save their results, and for split
                                   // control flow the ClearPasses and QueryPasses of its stencil bits
  int texture_variables = 0;
  int cuts = 0;                      // subtrees evaluated in passes of their own
  int split_control_flow = 0;        // varying conditionals and loops run as passes under a stencil bit
  unsigned stencil_bits_used = 0;    // their bits, and the coverage bit (pass::PassProgram::stencil_bits_used)
  std::vector<int> saved_registers;  // registers kept in texture variables across passes
  std::string description;           // for --explain: every pass, what it computes and what it costs
};

// `program` (one pass's worth, as select_glsl writes it) as passes that each fit `limits`: statements are packed
// greedily into passes in order; a statement that does not fit a pass alone has subtrees cut bottom-up (RDS's
// rule: at a node over the budget, its costliest operands become passes of their own, saved to texture variables
// and read back window-aligned); a varying conditional or loop that does not fit one pass (or that saves a
// register a later pass reads) is split as gl12 runs it: its relation sets a stencil bit, its branches (or body)
// are partitioned in turn as passes under that bit, and a loop repeats while an occlusion query counts a pixel
// still in it; a register read in another pass than its save is saved to a texture variable. Throws
// SelectionError, naming the statement's line and the limit, for a node that alone exceeds a limit (a lighting
// term with too many lights, an operation needing more texture units than there are), for a relation whose pass
// exceeds one, and for split control flow nested deeper than the 7 stencil bits.
PartitionedProgram partition_program(const pass::FragmentProgram& program, const ProgramLimits& limits,
                                     const ResourceContext& context);

// The fewest passes of any partition of `program` (every set of cut subtrees × every set of pass boundaries
// between statements), found by exhaustive search; nullopt when the program has control flow, more than
// `max_cut_candidates` nodes that could be cut, or more than 16 choices in all, or when no partition fits.
inline constexpr int exhaustive_max_cut_candidates = 12;
std::optional<int> optimal_pass_count(const pass::FragmentProgram& program, const ProgramLimits& limits,
                                      const ResourceContext& context,
                                      int max_cut_candidates = exhaustive_max_cut_candidates);

}  // namespace mpshade::select
