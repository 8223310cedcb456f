// The benchmarks' quad scene and one-kind pass programs (see pass_programs.h).
#include "perf/pass_programs.h"

#include "core/gl/pass_executor.h"

namespace mpshade::perf {

gl::OffscreenContext& benchmark_context() {
  static gl::OffscreenContext instance;
  return instance;
}

scene::Scene quad_scene(int size) {
  scene::Scene scene;
  scene.width = size;
  scene.height = size;
  scene.objects.push_back({scene::GeometryKind::quad, scene::Matrix4::identity(), {}, {}});
  scene.lights.push_back(scene::distant_light_toward({1, 1, 2}));
  return scene;
}

const char* kind_name(PassKind kind) {
  switch (kind) {
    case PassKind::constant: return "geom_constant";
    case PassKind::constant_blended: return "geom_constant_blended";
    case PassKind::constant_bounding_box: return "geom_constant_box";
    case PassKind::texture: return "geom_texture";
    case PassKind::project: return "geom_project";
    case PassKind::environment: return "geom_environment";
    case PassKind::diffuse: return "geom_diffuse";
    case PassKind::specular: return "geom_specular";
    case PassKind::restore: return "geom_restore";
    case PassKind::restore_bounding_box: return "geom_restore_box";
    case PassKind::colour_matrix: return "copy_colour_matrix";
    case PassKind::lookup: return "copy_lookup";
    case PassKind::scale_bias: return "copy_scale_bias";
    case PassKind::dependent_read: return "copy_dependent_read";
    case PassKind::save: return "copytex";
    case PassKind::query: return "query";
    case PassKind::clear: return "clear";
  }
  return "?";
}

pass::PassState geometry_state(bool blend) {
  pass::PassState state;
  state.depth = {true, pass::Comparison::equal, false};
  if (blend)
    state.blend = {true, pass::BlendEquation::add, pass::BlendFactor::destination_colour, pass::BlendFactor::zero};
  return state;
}

namespace {

// Bounding-box passes select the object's pixels by the coverage bit the pre-pass sets.
pass::PassState under_coverage_bit() {
  pass::PassState state;
  state.stencil.enabled = true;
  state.stencil.comparison = pass::Comparison::equal;
  state.stencil.reference = gl::coverage_stencil_bit;
  state.stencil.read_mask = gl::coverage_stencil_bit;
  return state;
}

pass::Pass pass_of(PassKind kind, int index) {
  using pass::GeomPass;
  switch (kind) {
    case PassKind::constant:
      return GeomPass{pass::ConstantColour{{0.5, 0.5, 0.5, 1}, -1}, {}, geometry_state(false), {}};
    case PassKind::constant_blended:
      return GeomPass{pass::ConstantColour{{0.99, 0.99, 0.99, 1}, -1}, {}, geometry_state(true), {}};
    case PassKind::constant_bounding_box:
      return GeomPass{pass::ConstantColour{{0.5, 0.5, 0.5, 1}, -1},
                      pass::Coverage::bounding_box_under_stencil,
                      under_coverage_bit(),
                      {}};
    case PassKind::texture:
      return GeomPass{
          pass::TextureLookup{"noise", scene::Matrix4::identity(), {1, 1, 1, 1}}, {}, geometry_state(false), {}};
    case PassKind::project:
      return GeomPass{pass::ProjectiveLookup{"noise", scene::Matrix4::identity()}, {}, geometry_state(false), {}};
    case PassKind::environment: return GeomPass{pass::EnvironmentLookup{"sky"}, {}, geometry_state(false), {}};
    case PassKind::diffuse:
      return GeomPass{pass::Lighting{pass::LightingTerm::diffuse, 0, {}}, {}, geometry_state(false), {}};
    case PassKind::specular:
      return GeomPass{pass::Lighting{pass::LightingTerm::specular, 30, {}}, {}, geometry_state(false), {}};
    case PassKind::restore: return GeomPass{pass::RestoreVariable{0}, {}, geometry_state(false), {}};
    case PassKind::restore_bounding_box:
      return GeomPass{pass::RestoreVariable{0}, pass::Coverage::bounding_box_under_stencil, under_coverage_bit(), {}};
    case PassKind::colour_matrix: return pass::CopyPass{pass::ColourMatrix{}, {}, {}};
    case PassKind::lookup: return pass::CopyPass{pass::ChannelLookup{0}, {}, {}};
    case PassKind::scale_bias:
      return pass::CopyPass{pass::ScaleBias{{0.5, 0.5, 0.5, 1}, {0.25, 0.25, 0.25, 0}}, {}, {}};
    case PassKind::dependent_read: return pass::CopyPass{pass::DependentRead{"noise"}, {}, {}};
    case PassKind::save: return pass::CopyTexturePass{0, {}};
    case PassKind::query: {
      // Stencil bit 0x01 is never set here, so the query counts nothing and never jumps back.
      pass::PassState nowhere;
      nowhere.stencil.enabled = true;
      nowhere.stencil.comparison = pass::Comparison::equal;
      nowhere.stencil.reference = 0x01;
      nowhere.stencil.read_mask = 0x01;
      return pass::QueryPass{nowhere, index, 1, {}};
    }
    case PassKind::clear: return pass::ClearPass{0x01, {}};
  }
  return pass::ClearPass{0x01, {}};
}

}  // namespace

pass::PassProgram program_of(PassKind kind, int count) {
  pass::PassProgram program;
  program.texture_variable_count = 1;
  pass::LookupTable table{"identity", 256, {}};
  for (auto& channel : table.entries)
    for (int i = 0; i < 256; ++i) channel.push_back(i / 255.0);
  program.lookup_tables.push_back(table);
  program.passes.emplace_back(pass::CopyTexturePass{0, {}});  // so restores read a defined texture
  for (int i = 0; i < count; ++i) program.passes.push_back(pass_of(kind, static_cast<int>(program.passes.size())));
  return program;
}

}  // namespace mpshade::perf
