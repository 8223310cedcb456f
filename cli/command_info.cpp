// mpshade info: what OpenGL this machine gives mpshade, and what each framebuffer precision really does
// with extreme values (measured by core/gl/format_probe, never assumed).
#include <cmath>
#include <cstdio>
#include <string>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "core/gl/format_probe.h"
#include "core/gl/gl_error.h"
#include "core/gl/offscreen_context.h"
#include "core/gl/render_target.h"
#include "core/support/build_info.h"

namespace mpshade::cli {

namespace {

std::string describe_read_back(float written, float read_back) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(read_back));
  std::string result = text;
  bool same = (std::isnan(written) && std::isnan(read_back)) || written == read_back;
  if (same) return result + " (kept)";
  return result;
}

int run_info() {
  try {
    gl::OffscreenContext context;
    const gl::ContextInfo& info = context.info();
    std::printf("mpshade %s (commit %s)\n", build_version(), build_commit());
    std::printf("GL_RENDERER  %s\nGL_VERSION   %s\nGL_VENDOR    %s\nGLSL         %s\n", info.renderer.c_str(),
                info.version.c_str(), info.vendor.c_str(), info.glsl_version.c_str());
    std::printf("max texture size %d, max renderbuffer size %d\n\n", info.max_texture_size, info.max_renderbuffer_size);

    std::printf("%-44s", "value written -> read back");
    for (Precision precision : all_precisions) std::printf(" %-22s", std::string(precision_name(precision)).c_str());
    std::printf("\n");
    const auto& cases = gl::format_probe_cases();
    std::vector<std::vector<gl::ProbeResult>> per_precision;
    per_precision.reserve(all_precisions.size());
    for (Precision precision : all_precisions) per_precision.push_back(gl::probe_format(precision));
    for (size_t index = 0; index < cases.size(); ++index) {
      std::printf("%-44s", cases[index].name.c_str());
      for (const auto& results : per_precision) {
        float expected = cases[index].additive ? cases[index].written * 2 : cases[index].written;
        std::printf(" %-22s", describe_read_back(expected, results[index].read_back).c_str());
      }
      std::printf("\n");
    }
    gl::RenderTarget target(Precision::rgba8, 1, 1);
    std::printf("\nstencil bits of the depth/stencil attachment: %d\n", target.stencil_bits());
    return exit_success;
  } catch (const gl::GlError& error) {
    std::fprintf(stderr, "mpshade info: error: %s\n", error.what());
    return exit_failure;
  }
}

}  // namespace

Command add_info_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "info", "Show the OpenGL implementation and what each framebuffer precision does with extreme values");
  return {app, run_info};
}

}  // namespace mpshade::cli
