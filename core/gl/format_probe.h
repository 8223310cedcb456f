// Measures what this driver's framebuffer formats really do with extreme values.
//
// DESIGN asks that format behaviour be measured, not assumed (llvmpipe saturates binary16 overflow to
// 65504 rather than producing +inf, for example). The probe draws one quad per value into a 1x1 target
// of each precision and reads the pixel back; `mpshade info` prints the table and the tests pin it.
#pragma once

#include <string>
#include <vector>

#include "core/support/precision.h"

namespace mpshade::gl {

struct ProbeCase {
  std::string name;       // what the case checks, e.g. "write 70000 (above binary16 max)"
  float written = 0;      // the value drawn (for blend cases: the value drawn twice with ONE,ONE)
  bool additive = false;  // drawn twice with additive blending instead of once without blending
};

struct ProbeResult {
  ProbeCase probe;
  float read_back = 0;
};

// The fixed list of probe cases, in the order they are reported.
const std::vector<ProbeCase>& format_probe_cases();

// Runs every probe case at `precision`. Requires a current OffscreenContext.
std::vector<ProbeResult> probe_format(Precision precision);

}  // namespace mpshade::gl
