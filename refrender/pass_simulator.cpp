// CPU replay of pass lists: the fixed-function per-fragment pipeline of OpenGL, written out per pixel.
#include "refrender/pass_simulator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/gl/pass_executor.h"
#include "core/pass/pass_text.h"
#include "core/scene/screen_bounds.h"
#include "core/support/internal_error.h"
#include "core/support/user_error.h"
#include "refrender/format_emulation.h"
#include "refrender/lighting.h"
#include "refrender/sphere_map.h"
#include "refrender/texture_sampling.h"

namespace mpshade::reference {

namespace {

using Pixel = std::array<double, 4>;

struct Machine {
  const SimulationOptions& options;
  bool clamp_fragment_colours = false;  // of the program being replayed
  int width, height;
  std::vector<Pixel> framebuffer;
  std::vector<unsigned> stencil;

  bool emulating() const { return options.mode == SimulationMode::emulate; }
  // GPU arithmetic is binary32: in emulate mode every computed value is rounded to it.
  double gpu(double value) const { return emulating() ? static_cast<double>(static_cast<float>(value)) : value; }
  Pixel gpu(const Pixel& p) const { return {gpu(p[0]), gpu(p[1]), gpu(p[2]), gpu(p[3])}; }
  // What a colour buffer of the precision holds after a write.
  // A fixed-point (rgba8) colour buffer holds only [0, 1]: the compiler relies on that range (it adds no clamp
  // passes at rgba8), so even exact mode keeps it, without the rounding.
  bool fixed_point() const { return options.precision == Precision::rgba8; }
  double store(double value) const {
    if (emulating()) return emulate_framebuffer_store(options.precision, static_cast<float>(value));
    return fixed_point() ? std::clamp(value, 0.0, 1.0) : value;
  }
  Pixel store(const Pixel& p) const { return {store(p[0]), store(p[1]), store(p[2]), store(p[3])}; }
  // The GPU's clamp to [0, 1]: llvmpipe's fragment-colour clamp and GLSL's clamp() turn NaN into 0 (measured,
  // docs/ARCHITECTURE.md "Known problems"); exact mode keeps NaN visible, as the reference does.
  double clamp_unit(double value) const {
    if (emulating() && std::isnan(value)) return 0;
    return std::clamp(value, 0.0, 1.0);
  }
};

bool compare(pass::Comparison comparison, double a, double b) {
  switch (comparison) {
    case pass::Comparison::never: return false;
    case pass::Comparison::less: return a < b;
    case pass::Comparison::less_equal: return a <= b;
    case pass::Comparison::equal: return a == b;
    case pass::Comparison::greater_equal: return a >= b;
    case pass::Comparison::greater: return a > b;
    case pass::Comparison::not_equal: return a != b;
    case pass::Comparison::always: return true;
  }
  MPSHADE_UNREACHABLE("Comparison");
}

unsigned stencil_result(pass::StencilOperation operation, unsigned value, unsigned reference) {
  switch (operation) {
    case pass::StencilOperation::keep: return value;
    case pass::StencilOperation::zero: return 0;
    case pass::StencilOperation::replace: return reference & 0xff;
    case pass::StencilOperation::increment: return value < 0xff ? value + 1 : 0xff;
    case pass::StencilOperation::decrement: return value > 0 ? value - 1 : 0;
    case pass::StencilOperation::invert: return ~value & 0xff;
  }
  MPSHADE_UNREACHABLE("StencilOperation");
}

double factor(pass::BlendFactor f, const Pixel& source, const Pixel& destination, size_t channel) {
  switch (f) {
    case pass::BlendFactor::zero: return 0;
    case pass::BlendFactor::one: return 1;
    case pass::BlendFactor::source_colour: return source[channel];
    case pass::BlendFactor::one_minus_source_colour: return 1 - source[channel];
    case pass::BlendFactor::destination_colour: return destination[channel];
    case pass::BlendFactor::one_minus_destination_colour: return 1 - destination[channel];
    case pass::BlendFactor::source_alpha: return source[3];
    case pass::BlendFactor::one_minus_source_alpha: return 1 - source[3];
    case pass::BlendFactor::destination_alpha: return destination[3];
    case pass::BlendFactor::one_minus_destination_alpha: return 1 - destination[3];
  }
  MPSHADE_UNREACHABLE("BlendFactor");
}

// ---- Texture-environment stages (target combiners) ----

// An argument as its operand reads its source: alpha operands broadcast the alpha; in the alpha channel a colour
// operand reads the alpha itself (GL's alpha operands are SRC_ALPHA and ONE_MINUS_SRC_ALPHA only).
Pixel operand_value(const Machine& m, pass::CombineOperand operand, const Pixel& source) {
  switch (operand) {
    case pass::CombineOperand::colour: return source;
    case pass::CombineOperand::one_minus_colour:
      return {m.gpu(1 - source[0]), m.gpu(1 - source[1]), m.gpu(1 - source[2]), m.gpu(1 - source[3])};
    case pass::CombineOperand::alpha: return {source[3], source[3], source[3], source[3]};
    case pass::CombineOperand::one_minus_alpha: {
      const double inverted = m.gpu(1 - source[3]);
      return {inverted, inverted, inverted, inverted};
    }
  }
  MPSHADE_UNREACHABLE("CombineOperand");
}

// One stage: the texture-environment equation of its function (OpenGL 4.5 compatibility profile, table 16.2;
// ARB_texture_env_dot3), times its scale, clamped to [0, 1] as the specification has every stage. (llvmpipe
// leaves out the clamp where arguments in [0, 1] cannot leave the range; the compiler folds only such arguments,
// so where it errs, this clamp and the GL disagree and oracle (b) sees it.)
Pixel combine_stage(const Machine& m, const pass::CombinerStage& stage, const std::array<Pixel, 3>& a) {
  Pixel out{};
  auto each = [&](auto f) {
    for (size_t c = 0; c < 4; ++c) out[c] = m.gpu(f(c));
  };
  switch (stage.function) {
    case pass::CombineFunction::replace: out = a[0]; break;
    case pass::CombineFunction::modulate: each([&](size_t c) { return a[0][c] * a[1][c]; }); break;
    case pass::CombineFunction::add: each([&](size_t c) { return a[0][c] + a[1][c]; }); break;
    case pass::CombineFunction::add_signed: each([&](size_t c) { return m.gpu(a[0][c] + a[1][c]) - 0.5; }); break;
    case pass::CombineFunction::interpolate:
      each([&](size_t c) { return m.gpu(a[0][c] * a[2][c]) + m.gpu(a[1][c] * m.gpu(1 - a[2][c])); });
      break;
    case pass::CombineFunction::subtract: each([&](size_t c) { return a[0][c] - a[1][c]; }); break;
    case pass::CombineFunction::dot3_rgb:
    case pass::CombineFunction::dot3_rgba: {
      double dot = 0;
      for (size_t c = 0; c < 3; ++c) dot = m.gpu(dot + m.gpu(m.gpu(a[0][c] - 0.5) * m.gpu(a[1][c] - 0.5)));
      dot = m.gpu(4 * dot);
      out = {dot, dot, dot, stage.function == pass::CombineFunction::dot3_rgba ? dot : a[0][3]};
      break;
    }
  }
  for (size_t c = 0; c < 4; ++c) out[c] = m.clamp_unit(out[c] * (c < 3 ? stage.rgb_scale : stage.alpha_scale));
  return out;
}

// The per-fragment operations after shading, in OpenGL's order: alpha test, stencil test and operations,
// blending, colour mask, store. The depth test has already passed: only visible pixels get here.
void write_fragment(Machine& m, const pass::PassState& state, size_t p, Pixel source) {
  if (m.clamp_fragment_colours)
    for (double& c : source) c = m.clamp_unit(c);
  if (state.alpha_test.enabled) {
    // glAlphaFunc clamps its reference to [0, 1]; the fragment's alpha is compared unclamped (the
    // executor switches fragment colour clamping off).
    double reference = m.gpu(std::clamp(state.alpha_test.reference, 0.0, 1.0));
    if (!compare(state.alpha_test.comparison, source[3], reference)) return;
  }
  if (m.fixed_point()) {
    // Fixed-point colour buffers clamp the source colour before blending (GL 4.5 §17.3.6.1).
    for (double& c : source) c = std::clamp(c, 0.0, 1.0);
  }
  if (state.stencil.enabled) {
    const pass::Stencil& s = state.stencil;
    unsigned value = m.stencil[p];
    bool passed = compare(s.comparison, s.reference & s.read_mask, value & s.read_mask);
    unsigned updated = stencil_result(passed ? s.on_pass : s.on_stencil_fail, value, s.reference);
    m.stencil[p] = (value & ~s.write_mask) | (updated & s.write_mask);
    if (!passed) return;
  }
  const Pixel& destination = m.framebuffer[p];
  Pixel result = source;
  if (state.blend.enabled) {
    for (size_t c = 0; c < 4; ++c) {
      double s = source[c] * factor(state.blend.source, source, destination, c);
      double d = destination[c] * factor(state.blend.destination, source, destination, c);
      switch (state.blend.equation) {
        case pass::BlendEquation::add: result[c] = s + d; break;
        case pass::BlendEquation::subtract: result[c] = s - d; break;
        case pass::BlendEquation::reverse_subtract: result[c] = d - s; break;
        case pass::BlendEquation::min: result[c] = std::fmin(source[c], destination[c]); break;
        case pass::BlendEquation::max: result[c] = std::fmax(source[c], destination[c]); break;
      }
    }
    result = m.gpu(result);
  }
  Pixel stored = m.store(result);
  const bool mask[4] = {state.mask.red, state.mask.green, state.mask.blue, state.mask.alpha};
  for (size_t c = 0; c < 4; ++c)
    if (mask[c]) m.framebuffer[p][c] = stored[c];
}

Pixel as_pixel(const Colour& c) { return {c[0], c[1], c[2], c[3]}; }

// A fragment program (target glsl) at one pixel, as the executor's generated GLSL computes it: every operation
// in the GLSL's order, each result rounded to binary32 in emulate mode. Returns the final FB.
struct FragmentInterpreter {
  const Machine& m;
  const pass::FragmentProgram& program;
  const std::vector<Colour>& hidden_parameters;
  std::function<Pixel(const pass::FragmentSource&)> source;
  std::function<double(int table, double in, size_t channel)> table_entry;
  std::function<Pixel(const std::string& texture, double s, double t)> texture_at;
  Pixel framebuffer{};
  std::vector<Pixel> registers;

  Pixel node(int k) {
    const pass::FragmentNode& n = program.nodes.at(static_cast<size_t>(k));
    Pixel a{}, b{}, out{};
    if (n.operands[0] >= 0) a = node(n.operands[0]);
    if (n.operands[1] >= 0) b = node(n.operands[1]);
    auto each = [&](auto f) {
      for (size_t c = 0; c < 4; ++c) out[c] = m.gpu(f(c));
    };
    using pass::FragmentOperation;
    switch (n.operation) {
      case FragmentOperation::source: return source(n.source);
      case FragmentOperation::framebuffer: return framebuffer;
      case FragmentOperation::variable: return registers.at(static_cast<size_t>(n.index));
      case FragmentOperation::add: each([&](size_t c) { return a[c] + b[c]; }); break;
      case FragmentOperation::subtract: each([&](size_t c) { return a[c] - b[c]; }); break;
      case FragmentOperation::multiply: each([&](size_t c) { return a[c] * b[c]; }); break;
      case FragmentOperation::minimum: each([&](size_t c) { return std::fmin(a[c], b[c]); }); break;
      case FragmentOperation::maximum: each([&](size_t c) { return std::fmax(a[c], b[c]); }); break;
      case FragmentOperation::blend: each([&](size_t c) { return m.gpu(a[c] * m.gpu(1 - b[c])) + b[c]; }); break;
      case FragmentOperation::over:
        each([&](size_t c) { return m.gpu(b[c] * m.gpu(1 - a[3])) + m.gpu(a[c] * a[3]); });
        break;
      case FragmentOperation::under:
        each([&](size_t c) { return m.gpu(a[c] * m.gpu(1 - b[3])) + m.gpu(b[c] * b[3]); });
        break;
      case FragmentOperation::masked: each([&](size_t c) { return (n.mask >> c) & 1 ? b[c] : a[c]; }); break;
      case FragmentOperation::lookup: each([&](size_t c) { return table_entry(n.index, a[c], c); }); break;
      case FragmentOperation::transform: {
        scene::Vec4 v = scene::Vec4{a[0], a[1], a[2], a[3]} * n.matrix;
        const Pixel product = m.gpu(Pixel{v.x, v.y, v.z, v.w});
        each([&](size_t c) { return product[c] + n.bias[c]; });
        break;
      }
      case FragmentOperation::scale_bias: each([&](size_t c) { return m.gpu(a[c] * n.colour[c]) + n.bias[c]; }); break;
      case FragmentOperation::clamp: each([&](size_t c) { return m.clamp_unit(a[c]); }); break;
      case FragmentOperation::dependent_read: return m.gpu(texture_at(n.texture, a[0], a[1]));
    }
    return out;
  }

  bool holds(const pass::FragmentComparison& c) const {
    const double value =
        c.parameter_slot >= 0 ? hidden_parameters.at(static_cast<size_t>(c.parameter_slot))[3] : c.value;
    return compare(c.comparison, framebuffer.at(static_cast<size_t>(c.channel)), m.gpu(value));
  }
  bool holds(const pass::FragmentRelation& r) const {
    bool result = holds(r.first);
    for (const auto& [all_of, more] : r.combined) result = all_of ? (result && holds(more)) : (result || holds(more));
    return result;
  }

  void run(const std::vector<pass::FragmentStatement>& block) {
    for (const pass::FragmentStatement& statement : block) {
      if (const auto* assign = std::get_if<pass::FragmentAssign>(&statement)) {
        framebuffer = node(assign->node);
      } else if (const auto* save = std::get_if<pass::FragmentSave>(&statement)) {
        registers.at(static_cast<size_t>(save->variable)) = framebuffer;
      } else if (const auto* branch = std::get_if<pass::FragmentIf>(&statement)) {
        run(holds(branch->relation) ? branch->then_branch : branch->else_branch);
      } else if (const auto* loop = std::get_if<pass::FragmentLoop>(&statement)) {
        for (int i = 0; i < loop->max_iterations && holds(loop->relation); ++i) run(loop->body);
      }
    }
  }
};

Pixel run_fragment_program(const Machine& m, const pass::FragmentProgram& program, const Pixel& framebuffer,
                           const std::vector<Colour>& hidden_parameters,
                           std::function<Pixel(const pass::FragmentSource&)> source,
                           std::function<double(int, double, size_t)> table_entry,
                           std::function<Pixel(const std::string&, double, double)> texture_at) {
  FragmentInterpreter interpreter{m,
                                  program,
                                  hidden_parameters,
                                  std::move(source),
                                  std::move(table_entry),
                                  std::move(texture_at),
                                  framebuffer,
                                  std::vector<Pixel>(static_cast<size_t>(program.registers), Pixel{0, 0, 0, 0})};
  interpreter.run(program.body);
  return interpreter.framebuffer;
}

}  // namespace

SimulatedImage simulate_passes(const scene::Scene& scene, const std::vector<gl::GBuffer>& object_gbuffers,
                               const std::vector<pass::ObjectProgram>& objects,
                               const scene::TextureResolver& resolve_texture, const SimulationOptions& options) {
  MPSHADE_ASSERT(object_gbuffers.size() == objects.size(), "one G-buffer per object is needed");
  const int width = scene.width, height = scene.height;
  const size_t pixel_count = static_cast<size_t>(width) * static_cast<size_t>(height);
  Machine m{options, false, width, height, std::vector<Pixel>(pixel_count), std::vector<unsigned>(pixel_count, 0)};
  Pixel background = m.store(m.gpu(as_pixel(options.background)));
  std::fill(m.framebuffer.begin(), m.framebuffer.end(), background);
  std::vector<float> nearest_depth(pixel_count, 1.0f);

  std::map<std::string, scene::TextureImage> textures;
  auto texture = [&](const std::string& name, int pass_index) -> const scene::TextureImage& {
    auto found = textures.find(name);
    if (found != textures.end()) return found->second;
    std::optional<scene::TextureImage> image = resolve_texture(name);
    if (!image)
      throw UserError("pass " + std::to_string(pass_index) + ": unknown texture \"" + name +
                      "\" (neither a built-in texture nor a file in the texture directory)");
    return textures.emplace(name, std::move(*image)).first->second;
  };

  double aspect = static_cast<double>(width) / height;
  scene::Matrix4 world_to_view = scene::view_matrix(scene.camera);
  scene::Matrix4 world_to_clip = world_to_view * scene::projection_matrix(scene.camera, aspect);

  std::vector<bool> visible;  // the current object's pixels (its pre-pass)
  for (size_t object_number = 0; object_number < objects.size(); ++object_number) {
    const pass::ObjectProgram& object = objects[object_number];
    const pass::PassProgram& program = *object.program;
    m.clamp_fragment_colours = program.clamp_fragment_colours;
    const gl::GBuffer& g = object_gbuffers[object_number];
    MPSHADE_ASSERT(g.width == width && g.height == height, "G-buffer size differs from the scene's");
    MPSHADE_ASSERT(!g.depth.empty() && !g.position.empty() && !g.normal.empty() && !g.texcoord.empty(),
                   "the simulator needs position, normal, texcoord and depth in every object's G-buffer");
    const scene::SceneObject& scene_object = scene.objects[static_cast<size_t>(object.object_index)];
    scene::ScreenRectangle box =
        scene::screen_bounds(scene::transform_mesh(scene::tessellate(scene_object.geometry, scene_object.tessellation),
                                                   scene_object.object_to_world),
                             world_to_clip, width, height);

    // The pre-pass: depth LESS against the objects drawn before; visible pixels get the coverage bit. As in
    // the executor, surface shaders applied in turn to one object (consecutive programs of the same object)
    // share the first one's pre-pass.
    const bool same_object_as_before =
        object_number > 0 && objects[object_number - 1].object_index == object.object_index;
    if (!same_object_as_before) visible.assign(pixel_count, false);
    for (size_t p = 0; p < pixel_count && !same_object_as_before; ++p) {
      m.stencil[p] &= ~gl::coverage_stencil_bit;
      if (g.object_index[p] == object.object_index && g.depth[p] < nearest_depth[p]) {
        visible[p] = true;
        nearest_depth[p] = g.depth[p];
        m.stencil[p] |= gl::coverage_stencil_bit;
      }
    }

    std::vector<std::vector<Pixel>> variables(static_cast<size_t>(program.texture_variable_count),
                                              std::vector<Pixel>(pixel_count, Pixel{0, 0, 0, 0}));
    // Lookup tables hold their entries at the framebuffer's precision, as the executor's table textures.
    std::vector<scene::TextureImage> tables;
    for (const pass::LookupTable& table : program.lookup_tables) {
      scene::TextureImage image{
          table.function, table.size, 1, {}, scene::TextureWrap::clamp_to_edge, scene::TextureFilter::linear};
      for (int i = 0; i < table.size; ++i) {
        scene::Texel texel;
        for (size_t c = 0; c < 4; ++c) {
          double entry = table.entries[c][static_cast<size_t>(i)];
          // gl12's tables have the framebuffer's format; glsl's are binary32 (PassProgram::tables_in_binary32).
          texel[c] = static_cast<float>(program.tables_in_binary32 ? entry : m.store(entry));
        }
        image.texels.push_back(texel);
      }
      tables.push_back(std::move(image));
    }

    // The colour a fragment source gives at pixel p (of pass `index`, for messages).
    auto source_value = [&](const pass::FragmentSource& from, size_t p, int index) -> Pixel {
      Pixel source{0, 0, 0, 1};
      scene::Vec3 position{g.position[p][0], g.position[p][1], g.position[p][2]};
      scene::Vec3 normal = scene::normalize({g.normal[p][0], g.normal[p][1], g.normal[p][2]});
      if (const auto* c = std::get_if<pass::ConstantColour>(&from)) {
        source = as_pixel(c->parameter_slot >= 0 ? object.hidden_parameters.at(static_cast<size_t>(c->parameter_slot))
                                                 : c->value);
      } else if (const auto* r = std::get_if<pass::RestoreVariable>(&from)) {
        source = variables.at(static_cast<size_t>(r->texture_variable))[p];
      } else if (const auto* t = std::get_if<pass::TextureLookup>(&from)) {
        scene::Vec4 c = scene::Vec4{g.texcoord[p][0], g.texcoord[p][1], 0, 1} * t->coordinate_matrix;
        source = as_pixel(sample_texture(texture(t->texture, index), m.gpu(c.x / c.w), m.gpu(c.y / c.w)));
        for (size_t k = 0; k < 4; ++k) source[k] = m.gpu(source[k]) * t->modulate[k];
      } else if (const auto* pr = std::get_if<pass::ProjectiveLookup>(&from)) {
        scene::Vec4 c = scene::Vec4{position.x, position.y, position.z, 1} * pr->projection_matrix;
        source = as_pixel(sample_texture(texture(pr->texture, index), m.gpu(c.x / c.w), m.gpu(c.y / c.w)));
      } else if (const auto* e = std::get_if<pass::EnvironmentLookup>(&from)) {
        // GL's sphere map on the eye-space reflection vector (the executor's program: sphere_map.h).
        SphereMapCoordinates st = sphere_map_coordinates(scene.camera, world_to_view, position, normal);
        source = as_pixel(sample_texture(texture(e->texture, index), m.gpu(st.s), m.gpu(st.t)));
      } else if (const auto* l = std::get_if<pass::Lighting>(&from)) {
        LightingResult light;
        const std::vector<scene::Light> lights = pass::selected_lights(l->term, l->selection, scene.lights);
        switch (l->term) {
          case pass::LightingTerm::ambient: light = ambient_light(lights); break;
          case pass::LightingTerm::diffuse: light = diffuse_light(lights, position, normal); break;
          case pass::LightingTerm::specular:
            light = specular_light(lights, scene.camera, position, normal, l->specular_exponent);
            break;
        }
        source = {light.r, light.g, light.b, light.a};
      }
      return source;
    };
    // GL colour-table indexing of channel c of `in` in `table` (the executor's table_entry).
    auto table_entry = [&](const scene::TextureImage& table, double in, size_t c) {
      double index_value = m.gpu(m.clamp_unit(in) * (table.width - 1));
      return sample_texture(table, m.gpu((index_value + 0.5) / table.width), 0.5)[c];
    };

    int loop_start = -1, iterations_left = 0;
    for (int index = 0; index < static_cast<int>(program.passes.size()); ++index) {
      const pass::Pass& current = program.passes[static_cast<size_t>(index)];
      int next = index + 1;
      if (const auto* geom = std::get_if<pass::GeomPass>(&current)) {
        bool rectangle = geom->coverage == pass::Coverage::bounding_box_under_stencil;
        if (rectangle) {
          MPSHADE_ASSERT(!geom->state.depth.enabled, "bounding-box pass with a depth test");
        } else {
          MPSHADE_ASSERT(geom->state.depth.enabled && geom->state.depth.comparison == pass::Comparison::equal &&
                             !geom->state.depth.write,
                         "geometry pass without depth EQUAL (no write): " + pass::format_pass(current));
          MPSHADE_ASSERT(
              !geom->state.stencil.enabled || geom->state.stencil.on_depth_fail == pass::StencilOperation::keep,
              "geometry pass that changes the stencil on depth failure");
        }
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x) {
            size_t p = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            if (rectangle ? !box.contains(x, y) : !visible[p]) continue;
            Pixel source = source_value(geom->source, p, index);
            write_fragment(m, geom->state, p, m.gpu(source));
          }
      } else if (const auto* copy = std::get_if<pass::CopyPass>(&current)) {
        MPSHADE_ASSERT(!copy->state.depth.enabled, "copy pass with a depth test");
        std::vector<Pixel> snapshot = m.framebuffer;
        for (int y = box.y0; y < box.y1; ++y)
          for (int x = box.x0; x < box.x1; ++x) {
            size_t p = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            const Pixel& in = snapshot[p];
            Pixel out = in;
            if (const auto* cm = std::get_if<pass::ColourMatrix>(&copy->operation)) {
              scene::Vec4 v = scene::Vec4{in[0], in[1], in[2], in[3]} * cm->matrix;
              Colour bias = cm->bias;
              if (cm->bias_parameter_slot >= 0)
                for (size_t c = 0; c < 4; ++c)
                  bias[c] -= object.hidden_parameters.at(static_cast<size_t>(cm->bias_parameter_slot))[c];
              out = {v.x + bias[0], v.y + bias[1], v.z + bias[2], v.w + bias[3]};
            } else if (const auto* lk = std::get_if<pass::ChannelLookup>(&copy->operation)) {
              const scene::TextureImage& table = tables.at(static_cast<size_t>(lk->table));
              for (size_t c = 0; c < 4; ++c) out[c] = table_entry(table, in[c], c);
            } else if (const auto* d = std::get_if<pass::DependentRead>(&copy->operation)) {
              out = as_pixel(sample_texture(texture(d->texture, index), in[0], in[1]));
            } else if (const auto* sb = std::get_if<pass::ScaleBias>(&copy->operation)) {
              for (size_t c = 0; c < 4; ++c) out[c] = in[c] * sb->scale[c] + sb->bias[c];
            }
            write_fragment(m, copy->state, p, m.gpu(out));
          }
      } else if (const auto* save = std::get_if<pass::CopyTexturePass>(&current)) {
        std::vector<Pixel>& variable = variables.at(static_cast<size_t>(save->texture_variable));
        for (int y = box.y0; y < box.y1; ++y)
          for (int x = box.x0; x < box.x1; ++x) {
            size_t p = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            variable[p] = m.framebuffer[p];  // same format as the framebuffer: an exact copy
          }
      } else if (const auto* query = std::get_if<pass::QueryPass>(&current)) {
        long long counted = 0;
        const pass::Stencil& s = query->state.stencil;
        for (int y = box.y0; y < box.y1; ++y)
          for (int x = box.x0; x < box.x1; ++x) {
            size_t p = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            if (!s.enabled) {
              ++counted;
              continue;
            }
            unsigned value = m.stencil[p];
            bool passed = compare(s.comparison, s.reference & s.read_mask, value & s.read_mask);
            unsigned updated = stencil_result(passed ? s.on_pass : s.on_stencil_fail, value, s.reference);
            m.stencil[p] = (value & ~s.write_mask) | (updated & s.write_mask);
            if (passed) ++counted;
          }
        if (loop_start != query->jump_to) {
          loop_start = query->jump_to;
          iterations_left = query->max_iterations;
        }
        if (counted > 0) {
          if (--iterations_left < 0)
            throw UserError("pass " + std::to_string(index) + " (" + pass::format_pass(current) +
                            "): varying loop still running after " + std::to_string(query->max_iterations) +
                            " iterations");
          next = query->jump_to;
        } else {
          loop_start = -1;
        }
      } else if (const auto* clear = std::get_if<pass::ClearPass>(&current)) {
        for (int y = box.y0; y < box.y1; ++y)
          for (int x = box.x0; x < box.x1; ++x)
            m.stencil[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)] &=
                ~clear->stencil_bits;
      } else if (const auto* combiner = std::get_if<pass::CombinerPass>(&current)) {
        const bool rectangle = combiner->coverage == pass::Coverage::bounding_box_under_stencil;
        MPSHADE_ASSERT(rectangle != combiner->state.depth.enabled, "combiner pass whose depth test is not its cover's");
        // GL clamps the primary colour (a vertex colour) and, under fragment clamping, the environment colours.
        auto constant_value = [&](const pass::ConstantColour& constant) {
          Pixel value = m.gpu(source_value(constant, 0, index));
          for (double& c : value) c = m.clamp_unit(c);
          return value;
        };
        const Pixel primary = constant_value(combiner->primary_colour);
        std::vector<Pixel> constants;
        for (const pass::CombinerStage& stage : combiner->stages) constants.push_back(constant_value(stage.constant));
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x) {
            size_t p = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            if (rectangle ? !box.contains(x, y) : !visible[p]) continue;
            Pixel previous = primary;
            for (size_t k = 0; k < combiner->stages.size(); ++k) {
              const pass::CombinerStage& stage = combiner->stages[k];
              const Pixel texel = std::visit(
                  [&](const auto& read) -> Pixel {
                    if constexpr (std::is_same_v<std::decay_t<decltype(read)>, std::monostate>) {
                      return {1, 1, 1, 1};  // the executor's white texel
                    } else {
                      return m.gpu(source_value(read, p, index));
                    }
                  },
                  stage.texture);
              std::array<Pixel, 3> arguments{};
              for (size_t a = 0; a < 3; ++a) {
                const pass::CombineArgument& argument = stage.arguments[a];
                const Pixel* from = &previous;
                if (argument.source == pass::CombineSource::texture) from = &texel;
                if (argument.source == pass::CombineSource::constant) from = &constants[k];
                if (argument.source == pass::CombineSource::primary_colour) from = &primary;
                arguments[a] = operand_value(m, argument.operand, *from);
              }
              previous = combine_stage(m, stage, arguments);
            }
            write_fragment(m, combiner->state, p, previous);
          }
      } else if (const auto* shader = std::get_if<pass::ShaderPass>(&current)) {
        MPSHADE_ASSERT(shader->state.depth.enabled && shader->state.depth.comparison == pass::Comparison::equal,
                       "shader pass without depth EQUAL");
        for (size_t p = 0; p < pixel_count; ++p) {
          if (!visible[p]) continue;
          write_fragment(m, shader->state, p,
                         run_fragment_program(
                             m, shader->program, m.framebuffer[p], object.hidden_parameters,
                             [&](const pass::FragmentSource& from) { return m.gpu(source_value(from, p, index)); },
                             [&](int table, double in, size_t c) {
                               return table_entry(tables.at(static_cast<size_t>(table)), in, c);
                             },
                             [&](const std::string& name, double s, double t) {
                               return as_pixel(sample_texture(texture(name, index), s, t));
                             }));
        }
      }
      if (options.after_pass) options.after_pass(object_number, index, m.framebuffer);
      index = next - 1;
    }
  }
  return {width, height, std::move(m.framebuffer)};
}

}  // namespace mpshade::reference
