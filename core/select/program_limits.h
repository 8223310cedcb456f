// The resource budgets of one fragment program (`--limits instructions=N,textures=T,temporaries=R`, the
// ARB_fragment_program-era limits target glsl partitions a shader under), how they are written on the command
// line and in a configured target's name ("glsl:instructions=8:textures=2"), and how they are parsed.
#pragma once

#include <string>
#include <string_view>
#include <variant>

namespace mpshade::select {

// 0: no limit on that resource. How each is counted: core/select/glsl_partition.h and core/select/README.md.
struct ProgramLimits {
  int instructions = 0;
  int textures = 0;
  int temporaries = 0;
  bool unlimited() const { return instructions == 0 && textures == 0 && temporaries == 0; }
  friend bool operator==(const ProgramLimits&, const ProgramLimits&) = default;
};

// The budget the perf tools hold target glsl to beside the unlimited targets (the pass-count gate's baseline, the
// frame benchmark's targets, the partition gap): small enough that most corpus shaders with lighting, tables or
// control flow are partitioned.
inline constexpr ProgramLimits perf_reference_limits{20, 2, 4};

// "instructions=8,textures=2" (any subset of the three keys, each at most once, each a whole number from 1 to
// 1000000) into limits; else a message saying what is wrong and what the keys are. `separator` is ',' on the
// command line and ':' inside a configured target's name.
std::variant<ProgramLimits, std::string> parse_program_limits(std::string_view text, char separator = ',');

// The limits that are set, in the order instructions, textures, temporaries, joined by `separator`; empty when
// unlimited.
std::string program_limits_text(const ProgramLimits& limits, char separator = ',');

}  // namespace mpshade::select
