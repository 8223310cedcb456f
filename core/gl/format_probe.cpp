// Draws the probe values through the fixed-function pipeline and reads them back.
#include "core/gl/format_probe.h"

#include <limits>

#include "core/gl/gl_api.h"
#include "core/gl/gl_error.h"
#include "core/gl/render_target.h"

namespace mpshade::gl {

const std::vector<ProbeCase>& format_probe_cases() {
  static const std::vector<ProbeCase> cases = {
      {"0.5 (inside [0,1])", 0.5f, false},
      {"2.0 (above 1)", 2.0f, false},
      {"-0.5 (negative)", -0.5f, false},
      {"1 + 3/4 binary16 ulp (rounding mode)", 1.000732421875f, false},
      {"1e-6 (binary16 subnormal)", 1e-6f, false},
      {"1e-40 (binary32 subnormal)", 1e-40f, false},
      {"70000 (above binary16 max 65504)", 70000.0f, false},
      {"60000 + 60000 (blend overflow in binary16)", 60000.0f, true},
      {"+inf", std::numeric_limits<float>::infinity(), false},
      {"NaN", std::numeric_limits<float>::quiet_NaN(), false},
  };
  return cases;
}

std::vector<ProbeResult> probe_format(Precision precision) {
  RenderTarget target(precision, 1, 1);
  target.bind();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  // Flat shading hands the provoking vertex's colour to every fragment unchanged; smooth shading would
  // interpolate, and interpolating +inf gives NaN (inf - inf in the plane equation), which is a
  // property of interpolation, not of the framebuffer format being probed.
  glShadeModel(GL_FLAT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();

  std::vector<ProbeResult> results;
  for (const ProbeCase& probe : format_probe_cases()) {
    glDisable(GL_BLEND);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    if (probe.additive) {
      glEnable(GL_BLEND);
      glBlendEquation(GL_FUNC_ADD);
      glBlendFunc(GL_ONE, GL_ONE);
    }
    for (int draw = 0; draw < (probe.additive ? 2 : 1); ++draw) {
      glBegin(GL_TRIANGLE_STRIP);
      glColor4f(probe.written, probe.written, probe.written, probe.written);
      glVertex2f(-1, -1);
      glVertex2f(1, -1);
      glVertex2f(-1, 1);
      glVertex2f(1, 1);
      glEnd();
    }
    check_gl_errors("probe_format: drawing " + probe.name);
    results.push_back({probe, target.read_pixel(0, 0).r});
  }
  glDisable(GL_BLEND);
  glShadeModel(GL_SMOOTH);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return results;
}

}  // namespace mpshade::gl
