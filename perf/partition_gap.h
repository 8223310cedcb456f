// The partition gap: over the corpus, the passes target glsl's greedy partition makes under --limits against the
// fewest any partition makes (the exhaustive search of core/select/glsl_partition.h), for every surface shader
// small enough to search. `mpshade perf partition` prints it (perf/README.md has the measured table).
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "core/select/program_limits.h"
#include "core/support/precision.h"

namespace mpshade::perf {

struct ShaderGap {
  std::string test;  // corpus id
  int shader = 0;    // which surface shader of the test
  int greedy = 0;    // passes of the greedy partition (1: the program fits)
  int optimal = 0;   // the fewest passes of any partition
};

struct PartitionGap {
  int tests = 0;                     // corpus tests compiled
  int shaders = 0;                   // their surface shaders
  int partitioned = 0;               // shaders whose program exceeds a limit
  int unpartitionable = 0;           // shaders the greedy partition refuses (a node alone over a limit, …)
  int split_control_flow = 0;        // partitioned shaders with a varying conditional or loop split under stencil
  int split_passes = 0;              // the passes of those shaders' partitions
  int searched = 0;                  // partitioned shaders small enough for the exhaustive search
  std::vector<ShaderGap> gaps;       // every searched shader
  std::vector<std::string> refused;  // "TEST:LINE: the partition's error" for each refused shader
  std::vector<std::string> errors;   // tests that did not compile unlimited
};

// Compiles every test of `corpus` for target glsl (unlimited) at `precision` and partitions each surface shader's
// program under `limits`, greedily and, where it has at most exhaustive_max_cut_candidates cut candidates,
// exhaustively. Returns the reader's error text for an unreadable corpus.
std::variant<PartitionGap, std::string> measure_partition_gap(const std::string& corpus,
                                                              const select::ProgramLimits& limits, Precision precision);

// The summary table (Markdown) and the shaders whose greedy partition is not the fewest.
std::string format_partition_gap(const PartitionGap& gap, const select::ProgramLimits& limits);

}  // namespace mpshade::perf
