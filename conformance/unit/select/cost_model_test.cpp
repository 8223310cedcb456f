// The two cost models of gl12 selection: names, the save-or-redraw choice for one-pass variables, and the
// compile driver's second lowering — the programs of both models computing the same image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <variant>

#include "conformance/support/gl_test_environment.h"
#include "core/ir/shader_builder.h"
#include "core/pass/pass_text.h"
#include "core/render/multipass_render.h"
#include "core/render/shader_compilation.h"
#include "core/select/gl12.h"

namespace mpshade::select {
namespace {

pass::SourceOrigin line(int n) { return {"test.isl", n}; }

// FB = <value>; v = FB; then `uses` statements FB += v.
ir::Shader one_pass_variable_used(ir::NodeId (*value)(ir::ShaderBuilder&), int uses, const std::set<int>& saved = {}) {
  ir::ShaderBuilder b(false, saved);
  b.assign_framebuffer(value(b), line(1));
  b.save_framebuffer("v", line(2));
  b.assign_framebuffer(b.texture("noise"), line(3));
  for (int i = 0; i < uses; ++i) b.assign_framebuffer(b.add(b.framebuffer(), b.variable("v")), line(4 + i));
  return b.finish();
}
ir::NodeId diffuse_value(ir::ShaderBuilder& b) { return b.diffuse(); }
ir::NodeId constant_value(ir::ShaderBuilder& b) { return b.constant({0.25, 0.5, 0.75, 1}); }

SelectionOptions under(CostModel model) {
  SelectionOptions options;
  options.cost_model = model;
  return options;
}

TEST(CostModel, NamesAreTheCommandLineSpellings) {
  EXPECT_EQ(cost_model_name(CostModel::passes), "passes");
  EXPECT_EQ(cost_model_name(CostModel::estimated_time), "time");
  EXPECT_EQ(parse_cost_model("time"), CostModel::estimated_time);
  EXPECT_EQ(parse_cost_model("passes"), CostModel::passes);
  EXPECT_FALSE(parse_cost_model("seconds").has_value());
}

TEST(CostModel, TheBuilderCountsTheUsesOfAOnePassVariable) {
  ir::Shader shader = one_pass_variable_used(diffuse_value, 3);
  ASSERT_EQ(shader.one_pass_variables.size(), 1u);
  EXPECT_EQ(shader.one_pass_variables[0].name, "v");
  EXPECT_EQ(shader.one_pass_variables[0].uses, 3);
  EXPECT_FALSE(shader.one_pass_variables[0].saved);
  EXPECT_TRUE(shader.variable_names.empty());  // redrawn: no texture variable
}

TEST(CostModel, CountingPassesNeverSavesAOnePassVariable) {
  // A restore is one pass, as is the draw it replaces, and the save adds one: saving never wins.
  for (int uses : {1, 2, 5})
    EXPECT_TRUE(variables_worth_saving(one_pass_variable_used(diffuse_value, uses), under(CostModel::passes)).empty())
        << uses << " uses";
}

TEST(CostModel, NoModelSavesAValueUsedOnce) {
  // Saving a value read once adds a save and a restore and removes no draw.
  for (CostModel model : {CostModel::passes, CostModel::estimated_time}) {
    EXPECT_TRUE(variables_worth_saving(one_pass_variable_used(diffuse_value, 1), under(model)).empty());
    EXPECT_TRUE(variables_worth_saving(one_pass_variable_used(constant_value, 1), under(model)).empty());
  }
}

TEST(CostModel, EstimatedTimeSavesALightingValueUsedTwiceButRedrawsAConstant) {
  // Fragment lighting is the most expensive pass there is (perf/pass_kind_benchmark: ≈ 15 constant draws),
  // a restore is a texture fetch: one lighting pass, a save and two restores cost less than two lighting
  // passes. A constant draw costs less than a restore, so it is never worth saving.
  const SelectionOptions time = under(CostModel::estimated_time);
  EXPECT_EQ(variables_worth_saving(one_pass_variable_used(diffuse_value, 2), time), std::set<int>{0});
  EXPECT_TRUE(variables_worth_saving(one_pass_variable_used(constant_value, 5), time).empty());
}

TEST(CostModel, ASavedSiteBecomesATextureVariableWithOneLightingPass) {
  ir::Shader shader = one_pass_variable_used(diffuse_value, 2, {0});
  ASSERT_EQ(shader.one_pass_variables.size(), 1u);
  EXPECT_TRUE(shader.one_pass_variables[0].saved);
  EXPECT_EQ(shader.one_pass_variables[0].uses, 2);
  SelectionResult result = select_gl12(shader, under(CostModel::estimated_time));
  int lighting = 0, restores = 0, saves = 0;
  for (const pass::Pass& p : result.program.passes) {
    if (const auto* geom = std::get_if<pass::GeomPass>(&p)) {
      lighting += std::holds_alternative<pass::Lighting>(geom->source) ? 1 : 0;
      restores += std::holds_alternative<pass::RestoreVariable>(geom->source) ? 1 : 0;
    }
    saves += std::holds_alternative<pass::CopyTexturePass>(p) ? 1 : 0;
  }
  EXPECT_EQ(lighting, 1) << pass::format_pass_program(result.program);
  EXPECT_EQ(saves, 1);
  EXPECT_EQ(restores, 2);
}

// corpus/samples/diffuse_used_twice.isl: a diffuse value read twice, in isl (tests run from the repository
// root). Under `time` it is saved, under `passes` drawn twice.
const scene::ShaderSource lit_twice{"corpus/samples/diffuse_used_twice.isl", std::nullopt, ""};

int lighting_passes(const pass::PassProgram& program) {
  return static_cast<int>(std::count_if(program.passes.begin(), program.passes.end(), [](const pass::Pass& p) {
    const auto* geom = std::get_if<pass::GeomPass>(&p);
    return geom && std::holds_alternative<pass::Lighting>(geom->source);
  }));
}

TEST(CostModel, TheCompileDriverLowersAgainSavingWhatTheTimeModelChose) {
  const scene::ShaderSource& source = lit_twice;
  render::CompileSettings settings;
  std::string messages;
  std::optional<render::CompiledShader> by_passes = render::compile_shader(source, settings, messages);
  settings.cost_model = CostModel::estimated_time;
  std::optional<render::CompiledShader> by_time = render::compile_shader(source, settings, messages);
  ASSERT_TRUE(by_passes && by_time) << messages;
  EXPECT_EQ(messages, "");  // the second lowering's diagnostics are not reported again
  EXPECT_EQ(lighting_passes(by_passes->selection.program), 2);
  EXPECT_EQ(by_passes->selection.program.texture_variable_count, 0);
  EXPECT_EQ(lighting_passes(by_time->selection.program), 1) << pass::format_pass_program(by_time->selection.program);
  EXPECT_EQ(by_time->selection.program.texture_variable_count, 1);
  ASSERT_EQ(by_time->lowered.shader.one_pass_variables.size(), 1u);
  EXPECT_TRUE(by_time->lowered.shader.one_pass_variables[0].saved);
}

TEST(CostModel, BothModelsRenderTheSameImage) {
  // Saving at fp32 stores the value exactly (RGBA32F texture variables), so the two programs must agree to
  // the last bit up to the order of identical operations: well inside 1e-6.
  testing::gl_context();
  scene::SceneRequest request;
  request.scene.objects.push_back({scene::GeometryKind::sphere, scene::Matrix4::identity(), {}, {}});
  request.scene.objects[0].surface_shaders.push_back(lit_twice);
  request.scene.lights.push_back(scene::distant_light_toward({1, 1, 2}, {0.9, 0.8, 0.7}));
  render::MultipassSettings settings;
  auto by_passes = render::render_multipass(request, settings, scene::builtin_texture);
  settings.cost_model = CostModel::estimated_time;
  auto by_time = render::render_multipass(request, settings, scene::builtin_texture);
  ASSERT_TRUE(std::holds_alternative<render::MultipassRendering>(by_passes));
  ASSERT_TRUE(std::holds_alternative<render::MultipassRendering>(by_time));
  const image::Image& a = std::get<render::MultipassRendering>(by_passes).image;
  const image::Image& b = std::get<render::MultipassRendering>(by_time).image;
  ASSERT_EQ(a.pixel_count(), b.pixel_count());
  double largest = 0, brightest = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const image::Rgba& p = a.at(x, y);
      const image::Rgba& q = b.at(x, y);
      for (auto [u, v] : {std::pair{p.r, q.r}, std::pair{p.g, q.g}, std::pair{p.b, q.b}, std::pair{p.a, q.a}})
        largest = std::max(largest, static_cast<double>(std::fabs(u - v)));
      brightest = std::max(brightest, static_cast<double>(p.g));
    }
  EXPECT_LE(largest, 1e-6);
  EXPECT_GT(brightest, 0.1);  // the sphere is lit: the comparison is not of two black images
  EXPECT_GT(std::get<render::MultipassRendering>(by_time).pass_count,
            std::get<render::MultipassRendering>(by_passes).pass_count);  // more passes, fewer lighting ones
}

}  // namespace
}  // namespace mpshade::select
