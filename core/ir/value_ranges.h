// Value-range analysis: for every node of an IR shader, an interval per channel that contains every value
// the node can compute at any pixel. core/select needs it to lower isl+ math: a lookup table covers a
// bounded domain, and a division needs a divisor that cannot be 0.
//
// The intervals are of the mathematical values (interval arithmetic over the IR's operators), with two
// facts of the machine folded in: a value stored in the framebuffer or a texture variable is clamped to
// [0, 1] when the store clamps (rgba8, or isl's explicit Clamp nodes), and a Function node computes the
// hull of its function at `function_samples` points spread evenly over its operand's interval — exactly the
// entries of the lookup table core/select builds for it, whose linear interpolation never leaves their
// hull. Leaves:
//   Constant             exactly its colour
//   Texture, Project,    the hull of the texture's texels per channel, RangeInputs::texture_ranges (times the
//   Environment,         modulation colour): bilinear filtering never leaves the hull of its texels. A texture
//   DependentRead        not listed there is taken as [0, 1] (`mpshade compile` knows no texture folder)
//   Ambient, Diffuse,    [0, bound] with alpha exactly 1, where bound is RangeInputs::ambient_light_sum /
//   Specular             direct_light_sum (the sum over the scene's lights of colour × intensity); unbounded
//                        above when the scene is not known
//   Parameter            unbounded: a hidden parameter changes without recompiling
//   Framebuffer          the framebuffer's interval where the statement starts; at the shader's start
//                        RangeInputs::incoming_framebuffer (the background or an earlier shader's result)
//   Variable             the framebuffer's interval where it was saved
// Control flow: a conditional joins (hull) the states after both branches; a loop iterates to a fixed point,
// widening a channel to unbounded after `loop_widening_after` rounds that still grow it. Relations do not
// narrow intervals (if (FB[0] > .5) does not make FB[0] ≥ .5 inside).
#pragma once

#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/ir/ir.h"

namespace mpshade::ir {

inline constexpr double infinite = std::numeric_limits<double>::infinity();

struct Interval {
  double low = -infinite;
  double high = infinite;
  bool bounded() const;
  bool contains(double x) const { return low <= x && x <= high; }
  friend bool operator==(const Interval&, const Interval&) = default;
};
using ChannelIntervals = std::array<Interval, 4>;

// "[0, 1]", "[-inf, 2.5]".
std::string format_interval(const Interval& interval);

// The hull of each texture's texels per channel, by texture name (core/render measures them); unbounded in a
// channel that holds NaN or an infinity.
using TextureRanges = std::map<std::string, ChannelIntervals>;

struct RangeInputs {
  bool stores_clamp_to_unit_range = false;  // rgba8: every framebuffer and texture-variable store clamps
  int function_samples = 1024;              // the lookup-table size Function nodes will be lowered with
  ChannelIntervals incoming_framebuffer;    // unbounded unless known
  // Σ colour · intensity per channel over the scene's ambient / direct lights; unbounded when unknown.
  Colour ambient_light_sum{infinite, infinite, infinite, infinite};
  Colour direct_light_sum{infinite, infinite, infinite, infinite};
  int loop_widening_after = 16;
  TextureRanges texture_ranges{};
};

struct ValueRanges {
  std::vector<ChannelIntervals> of_node;  // indexed by NodeId; unbounded for nodes no statement reaches
  // Function and Divide nodes: the interval of the operand the table reads (the function's argument, the
  // divisor) as the table's copy pass reads it, from the framebuffer (so clamped to [0, 1] at rgba8).
  std::map<NodeId, ChannelIntervals> table_domain;
  const ChannelIntervals& operator[](NodeId id) const { return of_node[static_cast<std::size_t>(id)]; }
};

// The sample points of a table of `size` entries over `domain`: x_i = low + (high − low) · i / (size − 1),
// the points where GL colour-table indexing (index = (x − low)/(high − low) · (size − 1)) lands exactly.
double table_sample_point(const Interval& domain, int i, int size);

// The interval of every node of `shader`, walking its statements in order (see above).
ValueRanges analyse_value_ranges(const Shader& shader, const RangeInputs& inputs);

}  // namespace mpshade::ir
