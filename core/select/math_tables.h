// isl+ math on varying values, made expressible for gl12: every Function node becomes range reduction and a
// lookup table, every Divide node a reciprocal table refined by one Newton step (core/select/README.md,
// "isl+ math", gives each built-in's lowering, its pass cost and its measured error).
//
// Function f(x) over the operand's interval [lo, hi] per channel (core/ir/value_ranges.h):
//   ScaleBias(x; scale 1/(hi − lo), bias −lo/(hi − lo))   maps [lo, hi] onto the table's [0, 1]
//                                                          (left out when every channel is [0, 1] already)
//   Lookup(table)                                          entry i of channel c = f(lo + (hi − lo)·i/(n − 1))
// Table entries are f itself: the table texture has the framebuffer's format, so a value the table cannot hold
// the framebuffer could not hold either, and no output scaling is needed.
//
// Divide a / b, with r = Lookup(ScaleBias(b)) a table of 1/x over b's interval:
//   fp16, fp32: a · (r · (2 − b · r))   one Newton step: the relative error e of r becomes e²
//   rgba8:      (a · (r·lo)) · 1/lo      the table holds lo/x (≤ 1, so the format can store it) and a final
//                                        ScaleBias restores the scale; no Newton step (1/255 steps dominate)
// The IR is a tree, so the Newton step's second use of b and r is a copy of their subtrees (drawn again,
// or saved once and restored, as the selector finds cheapest).
//
// Tables are built once per distinct function, domain and size. User errors (SelectionError naming the
// source line): an argument whose interval is unbounded, a function not finite somewhere in it, a divisor
// whose interval contains 0.
#pragma once

#include "core/ir/ir.h"
#include "core/select/gl12.h"

namespace mpshade::select {

// `shader` with no Function or Divide nodes left, its lookup tables extended by the math tables.
ir::Shader lower_math_through_tables(const ir::Shader& shader, const SelectionOptions& options);

}  // namespace mpshade::select
