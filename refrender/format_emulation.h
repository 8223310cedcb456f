// What storing a value into a framebuffer of each precision does, emulated on the CPU.
//
// The pass simulator's "emulating" mode applies this after every pass. It models llvmpipe as measured
// (docs/ARCHITECTURE.md, "Precision semantics"), not the IEEE default: binary16 stores round toward
// zero, so finite overflow saturates at ±65504; rgba8 clamps to [0,1] and rounds to the nearest k/255
// with NaN stored as 0. conformance/unit/refrender/format_emulation_test.cpp checks it value by value
// against the driver.
#pragma once

#include "core/support/precision.h"

namespace mpshade::reference {

// The value a framebuffer of `precision` holds after `value` (already a binary32 value in the GPU's
// arithmetic) is written to it.
double emulate_framebuffer_store(Precision precision, float value);

// binary32 → binary16 rounding toward zero, returned as the exact binary16 value.
double binary16_toward_zero(float value);
// The unorm8 store: clamp to [0, 1], round to the nearest k/255 (NaN → 0).
double unorm8_store(float value);

}  // namespace mpshade::reference
