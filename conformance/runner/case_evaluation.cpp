// Metrics of one case and the rule that turns them into a verdict (see case_evaluation.h).
#include "conformance/runner/case_evaluation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "conformance/metrics/statistics.h"
#include "core/pass/user_table.h"
#include "core/scene/texture.h"
#include "core/support/internal_error.h"
#include "refrender/format_emulation.h"

namespace mpshade::conformance {

namespace {

// -1 NaN, 1 +Inf, 2 −Inf, 0 finite.
int value_class(float value) {
  if (std::isnan(value)) return -1;
  if (std::isinf(value)) return value > 0 ? 1 : 2;
  return 0;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// The first pixel and channel where `violates(ref, test)` holds, described; empty when none.
template <typename Violates>
std::string first_violation(const image::Image& reference, const image::Image& test, Violates violates,
                            std::size_t& count) {
  std::string where;
  count = 0;
  static const char* channel_names[] = {"R", "G", "B", "A"};
  for (int y = 0; y < reference.height(); ++y) {
    for (int x = 0; x < reference.width(); ++x) {
      const float* r = &reference.at(x, y).r;
      const float* t = &test.at(x, y).r;
      for (int c = 0; c < 4; ++c) {
        if (!violates(r[c], t[c])) continue;
        if (count++ == 0)
          where = "first at (" + std::to_string(x) + ", " + std::to_string(y) + ") " + channel_names[c] + ": ref " +
                  number(r[c]) + ", result " + number(t[c]);
      }
    }
  }
  return where;
}

}  // namespace

std::string_view oracle_name(Oracle oracle) {
  switch (oracle) {
    case Oracle::compiler: return "compiler";
    case Oracle::executor: return "executor";
    case Oracle::precision: return "precision";
  }
  return "?";
}

double format_unit(Precision precision, double value) {
  double magnitude = std::fabs(value);
  // The GPU computes in binary32 from unit-scale inputs (normals, colours, texels), so below 1 its rounding
  // is absolute: N·L near 0 carries the error of the terms it cancels (measured: 25 binary32 ulp of a 0.0019
  // diffuse value on the smoke sphere). A unit of the floating formats is never below binary32's ulp of 1.
  const double arithmetic = 0x1p-23;
  switch (precision) {
    case Precision::rgba8: return 1.0 / 255;
    case Precision::fp16:
      if (!(magnitude >= 0x1p-14)) return std::max(0x1p-24, arithmetic);
      return std::max(arithmetic, std::ldexp(1.0, std::ilogb(std::min(magnitude, 65504.0)) - 10));
    case Precision::fp32:
      if (!(magnitude >= 1)) return arithmetic;
      return std::ldexp(1.0, std::ilogb(std::min(magnitude, 3.4028234663852886e38)) - 23);
  }
  return 1;
}

namespace {

// The worst of `difference(expected, actual)` over two pictures of one size (bottom row first).
template <typename Difference>
OracleCheck worst_difference(const Fp64Picture& expected, const Fp64Picture& actual, double bound,
                             Difference difference) {
  MPSHADE_ASSERT(expected.width == actual.width && expected.height == actual.height,
                 "the oracles' pictures differ in size");
  OracleCheck check;
  check.bound = bound;
  for (int y = 0; y < expected.height; ++y) {
    for (int x = 0; x < expected.width; ++x) {
      std::size_t index =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(expected.width) + static_cast<std::size_t>(x);
      const std::array<double, 4>& e = (*expected.pixels)[index];
      const std::array<double, 4>& a = (*actual.pixels)[index];
      for (std::size_t c = 0; c < 4; ++c) {
        double error;
        if (!std::isfinite(e[c]) || !std::isfinite(a[c])) {
          bool same_class = (std::isnan(e[c]) && std::isnan(a[c])) || e[c] == a[c];
          error = same_class ? 0 : std::numeric_limits<double>::infinity();
        } else {
          error = difference(e[c], a[c]);
        }
        if (error > check.error) {
          check.error = error;
          check.x = x, check.y = expected.height - 1 - y, check.channel = static_cast<int>(c);
          check.expected = e[c], check.actual = a[c];
        }
      }
    }
  }
  return check;
}

std::string located_values(const OracleCheck& check, const char* expected_name, const char* actual_name) {
  return "at (" + std::to_string(check.x) + ", " + std::to_string(check.y) + ") " + "RGBA"[check.channel] + ": " +
         expected_name + " " + number(check.expected) + ", " + actual_name + " " + number(check.actual);
}

}  // namespace

OracleCheck compiler_check(const Fp64Picture& reference, const Fp64Picture& exact_simulation, double bound) {
  return worst_difference(reference, exact_simulation, bound,
                          [](double r, double s) { return std::fabs(s - r) / std::max(1.0, std::fabs(r)); });
}

OracleCheck executor_check(const Fp64Picture& emulated_simulation, const Fp64Picture& gl, Precision precision,
                           double bound) {
  return worst_difference(emulated_simulation, gl, bound, [precision](double e, double g) {
    return std::fabs(g - e) / format_unit(precision, std::max(std::fabs(e), std::fabs(g)));
  });
}

std::vector<std::array<double, 4>> bottom_first_pixels(const image::Image& image) {
  std::vector<std::array<double, 4>> pixels(static_cast<std::size_t>(image.width()) *
                                            static_cast<std::size_t>(image.height()));
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const image::Rgba& p = image.at(x, image.height() - 1 - y);
      pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width()) + static_cast<std::size_t>(x)] = {
          p.r, p.g, p.b, p.a};
    }
  return pixels;
}

OracleCheck executor_check(const Fp64Picture& emulated_simulation, const image::Image& gl, Precision precision,
                           double bound) {
  std::vector<std::array<double, 4>> pixels = bottom_first_pixels(gl);
  return executor_check(emulated_simulation, Fp64Picture{gl.width(), gl.height(), &pixels}, precision, bound);
}

double table_interpolation_bound(const pass::LookupTable& table) {
  double step = 0, turn = 0;
  for (const std::vector<double>& entries : table.entries) {
    for (std::size_t i = 1; i < entries.size(); ++i) {
      step = std::max(step, std::fabs(entries[i] - entries[i - 1]));
      if (i + 1 < entries.size()) turn = std::max(turn, std::fabs(entries[i + 1] - 2 * entries[i] + entries[i - 1]));
    }
  }
  return 4 * (step + turn);
}

namespace {

using ChannelErrors = std::array<double, 4>;

// The largest step between neighbouring entries of each channel of a table.
ChannelErrors table_steps(const pass::LookupTable& table) {
  ChannelErrors steps{};
  for (std::size_t c = 0; c < 4; ++c)
    for (std::size_t i = 1; i < table.entries[c].size(); ++i)
      steps[c] = std::max(steps[c], std::fabs(table.entries[c][i] - table.entries[c][i - 1]));
  return steps;
}

// The largest slope of each channel of a table as a function of its input in [0, 1]: the largest step
// times (size − 1), the slope of the interpolation between entries.
ChannelErrors table_slopes(const pass::LookupTable& table) {
  ChannelErrors slopes = table_steps(table);
  for (double& slope : slopes) slope *= std::max(1, table.size - 1);
  return slopes;
}

// What each operation of a program adds to the error: a pass (for a shader pass, its one store), and a node of a
// shader pass's fragment program (target glsl), which is one operation as a gl12 pass is.
struct OwnErrors {
  std::function<double(const pass::Pass&)> of_pass;
  std::function<double(const pass::FragmentNode&)> of_node = [](const pass::FragmentNode&) { return 0.0; };
};

// The gains of one operation on its operand's error, per channel, as propagated_error describes them.
ChannelErrors through_table(const ChannelErrors& in, const pass::LookupTable& table) {
  ChannelErrors slopes = table_slopes(table), out{};
  for (std::size_t c = 0; c < 4; ++c) out[c] = in[c] * slopes[c];
  return out;
}
ChannelErrors through_matrix(const ChannelErrors& in, const scene::Matrix4& matrix) {
  ChannelErrors out{};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      out[static_cast<std::size_t>(j)] += std::fabs(matrix[i][j]) * in[static_cast<std::size_t>(i)];
  return out;
}
ChannelErrors through_scale(const ChannelErrors& in, const pass::Colour& scale) {
  ChannelErrors out{};
  for (std::size_t c = 0; c < 4; ++c) out[c] = in[c] * std::fabs(scale[c]);
  return out;
}
ChannelErrors larger(const ChannelErrors& a, const ChannelErrors& b) {
  ChannelErrors out{};
  for (std::size_t c = 0; c < 4; ++c) out[c] = std::max(a[c], b[c]);
  return out;
}

// The same propagation through a fragment program, node by node: a node's error is its operands' errors
// through its gain (binary operations add them, with gain 1 as gl12's blends), plus its own; FB and the
// registers carry theirs between statements; a conditional gives the larger of its branches, a loop's body
// counts once (as a gl12 loop's passes do).
struct FragmentErrors {
  const pass::FragmentProgram& program;
  const std::vector<pass::LookupTable>& tables;
  const OwnErrors& own;
  ChannelErrors framebuffer;
  std::vector<ChannelErrors> registers;
  // The errors the texture variables hold (a partitioned program's intermediates, glsl --limits): a restore
  // reads its variable's error back.
  const std::vector<ChannelErrors>& texture_variables;

  ChannelErrors node(int k) {
    const pass::FragmentNode& n = program.nodes.at(static_cast<std::size_t>(k));
    ChannelErrors a{}, b{}, out{};
    if (n.operands[0] >= 0) a = node(n.operands[0]);
    if (n.operands[1] >= 0) b = node(n.operands[1]);
    using pass::FragmentOperation;
    switch (n.operation) {
      case FragmentOperation::framebuffer: out = framebuffer; break;
      case FragmentOperation::variable: out = registers.at(static_cast<std::size_t>(n.index)); break;
      case FragmentOperation::source:
        if (const auto* restore = std::get_if<pass::RestoreVariable>(&n.source))
          out = texture_variables.at(static_cast<std::size_t>(restore->texture_variable));
        break;
      case FragmentOperation::lookup: out = through_table(a, tables.at(static_cast<std::size_t>(n.index))); break;
      case FragmentOperation::transform: out = through_matrix(a, n.matrix); break;
      case FragmentOperation::scale_bias: out = through_scale(a, n.colour); break;
      default:
        for (std::size_t c = 0; c < 4; ++c) out[c] = a[c] + b[c];
        break;
    }
    const double added = own.of_node(n);
    for (double& channel : out) channel += added;
    return out;
  }
  void run(const std::vector<pass::FragmentStatement>& block) {
    for (const pass::FragmentStatement& statement : block) {
      if (const auto* assign = std::get_if<pass::FragmentAssign>(&statement)) {
        framebuffer = node(assign->node);
      } else if (const auto* save = std::get_if<pass::FragmentSave>(&statement)) {
        registers.at(static_cast<std::size_t>(save->variable)) = framebuffer;
      } else if (const auto* branch = std::get_if<pass::FragmentIf>(&statement)) {
        const ChannelErrors before = framebuffer;
        const std::vector<ChannelErrors> saved = registers;
        run(branch->then_branch);
        const ChannelErrors then_framebuffer = framebuffer;
        std::vector<ChannelErrors> then_registers = registers;
        framebuffer = before, registers = saved;
        run(branch->else_branch);
        framebuffer = larger(framebuffer, then_framebuffer);
        for (std::size_t r = 0; r < registers.size(); ++r) registers[r] = larger(registers[r], then_registers[r]);
      } else if (const auto* loop = std::get_if<pass::FragmentLoop>(&statement)) {
        const ChannelErrors before = framebuffer;
        run(loop->body);
        framebuffer = larger(framebuffer, before);
      }
    }
  }
};

// Every node of a program's fragment programs adds its own error once: the plain (unpropagated) sum.
double plain_node_errors(const pass::PassProgram& program, const OwnErrors& own) {
  double sum = 0;
  for (const pass::Pass& p : program.passes)
    if (const auto* shader = std::get_if<pass::ShaderPass>(&p))
      for (const pass::FragmentNode& node : shader->program.nodes) sum += own.of_node(node);
  return sum;
}

// First-order propagation of errors through a program's passes: before each pass adds its own error
// (`own.of_pass`, the same in every channel), the error carried so far goes through the pass's gain per channel.
// A colour matrix (row vector · M, as the executor and the simulator apply it) makes channel j's error
// Σ_i |M[i][j]|·e_i; a table lookup multiplies channel c's error by the table's slope in c; a scale by
// |scale_c|. Draws, blends and clamps are counted with gain 1 (a blend adds a fresh value whose error is
// that pass's own term; a clamp only shrinks). A shader pass carries FB's error through its fragment program
// (FragmentErrors). Returns the largest channel's error after the last pass.
//
// A partitioned glsl program (--limits) passes values between its fragment programs through texture variables: a
// CopyTexturePass keeps the error FB carries at that point (the copy itself is exact: the variable has the
// framebuffer's format), and a restore in a later fragment program reads that error back. So each intermediate's
// one format rounding — the own term of the pass that wrote it, 4 units like any pass's store — reaches the
// result through the restore and the gains after it, once per intermediate write, as a gl12 pass's store does.
// Without this the fragment program's FB = f(restored values) would start from zero error and drop them.
double propagated_error(const pass::PassProgram& program, const OwnErrors& own) {
  ChannelErrors carried{};
  std::vector<ChannelErrors> texture_variables(static_cast<std::size_t>(program.texture_variable_count));
  for (const pass::Pass& p : program.passes) {
    if (const auto* save = std::get_if<pass::CopyTexturePass>(&p)) {
      texture_variables.at(static_cast<std::size_t>(save->texture_variable)) = carried;
    } else if (const auto* copy = std::get_if<pass::CopyPass>(&p)) {
      if (const auto* lookup = std::get_if<pass::ChannelLookup>(&copy->operation)) {
        carried = through_table(carried, program.lookup_tables.at(static_cast<std::size_t>(lookup->table)));
      } else if (const auto* matrix = std::get_if<pass::ColourMatrix>(&copy->operation)) {
        carried = through_matrix(carried, matrix->matrix);
      } else if (const auto* scale = std::get_if<pass::ScaleBias>(&copy->operation)) {
        carried = through_scale(carried, scale->scale);
      }
    } else if (const auto* shader = std::get_if<pass::ShaderPass>(&p)) {
      FragmentErrors errors{shader->program,
                            program.lookup_tables,
                            own,
                            carried,
                            std::vector<ChannelErrors>(static_cast<std::size_t>(shader->program.registers)),
                            texture_variables};
      errors.run(shader->program.body);
      carried = errors.framebuffer;
    }
    const double added = own.of_pass(p);
    for (double& channel : carried) channel += added;
  }
  return *std::max_element(carried.begin(), carried.end());
}

// What reading lookup table `table` adds to the compiler oracle's error: its binary32 storage (up to half an ulp
// of the largest entry, counted as a whole one) and, for a math table, its interpolation error.
double table_read_error(const pass::LookupTable& table) {
  double largest = 0;
  for (const std::vector<double>& entries : table.entries)
    for (double entry : entries) largest = std::max(largest, std::fabs(entry));
  double error = largest * 0x1p-23;
  if (!table.function.starts_with(pass::user_table_prefix)) error += table_interpolation_bound(table);
  return error;
}

}  // namespace

double compiler_error_bound(const std::vector<const pass::PassProgram*>& programs) {
  double bound = 1e-9;
  for (const pass::PassProgram* program : programs) {
    // Every table the simulator reads holds binary32 entries (a texture, as on the GPU): up to half an ulp of
    // the largest entry, counted as a whole one. A shader's own table adds nothing more (the reference
    // interpolates it as the passes do); a math table adds its interpolation error. The passes after a
    // table carry what it injected on, scaled by their gains (propagated_error): published/mp_julia_orbit3
    // reads its table three times, each read followed by J (column sum up to 12) and the next read's slope,
    // and measured 2.2e-6 against the 1.2e-7 of the unpropagated sum.
    OwnErrors own{[program](const pass::Pass& p) {
                    const auto* copy = std::get_if<pass::CopyPass>(&p);
                    const auto* lookup = copy ? std::get_if<pass::ChannelLookup>(&copy->operation) : nullptr;
                    if (!lookup) return 0.0;
                    return table_read_error(program->lookup_tables.at(static_cast<std::size_t>(lookup->table)));
                  },
                  [program](const pass::FragmentNode& node) {
                    if (node.operation != pass::FragmentOperation::lookup) return 0.0;
                    return table_read_error(program->lookup_tables.at(static_cast<std::size_t>(node.index)));
                  }};
    bound += propagated_error(*program, own);
  }
  return bound;
}

namespace {

// How far GL's bilinear read of texture `name` may stray from the emulation's, in absolute value. The texels
// are binary32, so llvmpipe filters them in float (its 8-bit fixed-point weights are the AoS path of unorm8
// formats only; lp_bld_sample_soa lerps float texels with float weights) and the weights are the emulation's:
// what differs is the coordinate. GL computes the texel coordinate s·W in binary32 (vertex transform,
// rasteriser interpolation, the divisions of projective and sphere-map lookups): count 4 roundings of
// 2^-24 relative each, on coordinates of magnitude ≤ 2 (the corpus's texture coordinates are the unit square
// rotated or scaled by ≤ 2, sphere-map coordinates lie in [0, 1], projected positions are those of unit-size
// objects), so the coordinate may be off by 4·2·2^-24·W = W·2^-21 texels per axis. Bilinear filtering
// changes by at most the largest step Δ between neighbouring texels per texel moved, per axis: the value may
// differ by 2·W·2^-21·Δ = W·Δ·2^-20 (W the larger side). Measured (issue 15, fp32): checker (W = 64, Δ = 1)
// 32 to 64 units of 2^-23 against this 512, bricks (W = 256, Δ = 0.6) up to 179 against 1229.
double texture_coordinate_error(const std::string& name) {
  std::optional<scene::TextureImage> texture = scene::builtin_texture(name);
  if (!texture) return 0;
  double step = 0;
  auto compare = [&](const scene::Texel& a, const scene::Texel& b) {
    for (std::size_t c = 0; c < 4; ++c) step = std::max(step, std::fabs(double(a[c]) - double(b[c])));
  };
  for (int row = 0; row < texture->height; ++row)
    for (int column = 0; column < texture->width; ++column) {
      // Neighbours with the wrap: repeat joins the last texel to the first.
      if (column + 1 < texture->width || texture->wrap == scene::TextureWrap::repeat)
        compare(texture->at(column, row), texture->at((column + 1) % texture->width, row));
      if (row + 1 < texture->height || texture->wrap == scene::TextureWrap::repeat)
        compare(texture->at(column, row), texture->at(column, (row + 1) % texture->height));
    }
  return std::max(texture->width, texture->height) * step * 0x1p-20;
}

// The texture a fragment source reads through a computed coordinate, or nullptr.
const std::string* texture_read_by(const pass::FragmentSource& source) {
  if (const auto* lookup = std::get_if<pass::TextureLookup>(&source)) return &lookup->texture;
  if (const auto* lookup = std::get_if<pass::ProjectiveLookup>(&source)) return &lookup->texture;
  if (const auto* lookup = std::get_if<pass::EnvironmentLookup>(&source)) return &lookup->texture;
  return nullptr;
}

// The texture a pass reads through a computed coordinate, or nullptr.
const std::string* texture_read_by(const pass::Pass& p) {
  if (const auto* geom = std::get_if<pass::GeomPass>(&p)) return texture_read_by(geom->source);
  if (const auto* copy = std::get_if<pass::CopyPass>(&p))
    if (const auto* read = std::get_if<pass::DependentRead>(&copy->operation)) return &read->texture;
  return nullptr;
}

// What raising to specular exponent e adds: a relative rounding error of GLSL's N·H becomes e times larger.
double specular_units(const pass::FragmentSource& source) {
  const auto* light = std::get_if<pass::Lighting>(&source);
  if (!light || light->term != pass::LightingTerm::specular) return 0;
  return 4 * std::max(0.0, std::fabs(light->specular_exponent) - 1);
}

}  // namespace

double executor_error_bound(const std::vector<const pass::PassProgram*>& programs, int pass_count,
                            Precision precision) {
  // Each pass may round differently on GL and in the emulation: 4 units (at least 8 in all). On top:
  // - specular(e) raises N·H to e: a relative rounding error of GLSL's N·H becomes e times larger
  //   (refrender/README.md measured 20 ulp for e = 20), so such a pass gets 4·e units instead of 4;
  // - a lookup table pass: llvmpipe's bilinear weights on the table texture have 8 fractional bits
  //   (core/select/README.md, "Error"), the emulation's are exact: the table's largest step / 256;
  // - a texture read: the coordinate's binary32 rounding (texture_coordinate_error).
  // What one pass adds, the later passes' gains carry on (propagated_error): the excess of the propagated
  // sum over the plain sum is added too (0 where every later gain is ≤ 1).
  const double unit = format_unit(precision, 1.0);
  auto table_filter = [&](const pass::PassProgram& program, int table) {
    ChannelErrors steps = table_steps(program.lookup_tables.at(static_cast<std::size_t>(table)));
    return *std::max_element(steps.begin(), steps.end()) / 256;
  };
  auto extra = [&](const pass::PassProgram& program, const pass::Pass& p) {
    double units = 0, absolute = 0;
    if (const auto* geom = std::get_if<pass::GeomPass>(&p)) units += specular_units(geom->source);
    if (const std::string* texture = texture_read_by(p)) absolute += texture_coordinate_error(*texture);
    if (const auto* copy = std::get_if<pass::CopyPass>(&p))
      if (const auto* lookup = std::get_if<pass::ChannelLookup>(&copy->operation))
        absolute += table_filter(program, lookup->table);
    // A texture-environment stage (target combiners) is one more operation, as a fragment program's node is: 4
    // units, and its texture read's coordinate error.
    if (const auto* combiner = std::get_if<pass::CombinerPass>(&p))
      for (const pass::CombinerStage& stage : combiner->stages) {
        units += 4;
        if (const auto* lookup = std::get_if<pass::TextureLookup>(&stage.texture))
          absolute += texture_coordinate_error(lookup->texture);
        if (const auto* lookup = std::get_if<pass::ProjectiveLookup>(&stage.texture))
          absolute += texture_coordinate_error(lookup->texture);
      }
    return units + absolute / unit;
  };
  // A fragment program's node (target glsl) is one operation, as a gl12 pass is: 4 units, and the same extras
  // for its specular term, texture read or table.
  auto node_units = [&](const pass::PassProgram& program, const pass::FragmentNode& node) {
    double units = 4, absolute = 0;
    if (node.operation == pass::FragmentOperation::source) {
      units += specular_units(node.source);
      if (const std::string* texture = texture_read_by(node.source)) absolute += texture_coordinate_error(*texture);
    }
    if (node.operation == pass::FragmentOperation::dependent_read) absolute += texture_coordinate_error(node.texture);
    if (node.operation == pass::FragmentOperation::lookup) absolute += table_filter(program, node.index);
    return units + absolute / unit;
  };
  double extras = 0, growth = 0;
  for (const pass::PassProgram* program : programs) {
    OwnErrors own{[&](const pass::Pass& p) { return 4 + extra(*program, p); },
                  [&](const pass::FragmentNode& node) { return node_units(*program, node); }};
    double plain = plain_node_errors(*program, own);
    for (const pass::Pass& p : program->passes) plain += 4 + extra(*program, p);
    extras += plain - 4.0 * static_cast<double>(program->passes.size());
    growth += std::max(0.0, propagated_error(*program, own) - plain);
  }
  return std::max(8.0, 4.0 * pass_count) + extras + growth;
}

void add_oracle_checks(CaseEvaluation& evaluation, const OracleCheck& compiler, const OracleCheck& executor,
                       const testfile::Expectation& expectation) {
  evaluation.compiler = compiler;
  evaluation.executor = executor;
  evaluation.disagreeing.clear();
  std::string oracle_lines;
  if (!compiler.holds()) {
    evaluation.disagreeing.push_back(Oracle::compiler);
    std::string line = "compiler oracle (simulator exact vs reference): error " + number(compiler.error) + " > bound " +
                       number(compiler.bound) + ", " + located_values(compiler, "reference", "simulator");
    if (expectation.divergence) {
      line += " (not a failure: the divergence is declared)";
    }
    oracle_lines += line + "\n";
  }
  if (!executor.holds()) {
    evaluation.disagreeing.push_back(Oracle::executor);
    oracle_lines += "executor oracle (GL vs simulator emulating the format): " + number(executor.error) +
                    " format units > bound " + number(executor.bound) + ", " +
                    located_values(executor, "simulator", "GL") + "\n";
  }
  if (!evaluation.precision_holds) evaluation.disagreeing.push_back(Oracle::precision);
  std::string precision_lines = evaluation.precision_holds ? "" : evaluation.explanation;
  if (!precision_lines.empty()) {
    // Each violated bound of (c) names its oracle, as (a) and (b) do.
    std::string named;
    std::size_t start = 0;
    while (start < precision_lines.size()) {
      std::size_t end = precision_lines.find('\n', start);
      named += "precision oracle (GL vs reference): " + precision_lines.substr(start, end - start) + "\n";
      start = end == std::string::npos ? precision_lines.size() : end + 1;
    }
    precision_lines = named;
  }
  bool compiler_fails = !compiler.holds() && !expectation.divergence;
  bool failed = compiler_fails || !executor.holds() || !evaluation.precision_holds;
  // A declared divergence's (a) excess is said in the message of a passing case too, so it stays visible.
  evaluation.explanation = oracle_lines + precision_lines;
  if (failed) {
    evaluation.status = CaseStatus::fail;
  } else {
    evaluation.status = expectation.divergence ? CaseStatus::expected_divergence : CaseStatus::pass;
  }
}

std::string_view case_status_name(CaseStatus status) {
  switch (status) {
    case CaseStatus::pass: return "pass";
    case CaseStatus::expected_divergence: return "expected-divergence";
    case CaseStatus::fail: return "fail";
    case CaseStatus::error: return "error";
    case CaseStatus::crash: return "crash";
    case CaseStatus::timeout: return "timeout";
    case CaseStatus::resource_error: return "resource-error";
    case CaseStatus::not_supported: return "not-supported";
  }
  return "?";
}

std::optional<CaseStatus> parse_case_status(std::string_view name) {
  for (CaseStatus status : all_case_statuses)
    if (case_status_name(status) == name) return status;
  return std::nullopt;
}

bool case_status_is_good(CaseStatus status) {
  return status == CaseStatus::pass || status == CaseStatus::expected_divergence || status == CaseStatus::not_supported;
}

image::Image stored_reference(const image::Image& reference, Precision precision) {
  image::Image stored = reference;
  for (image::Rgba& pixel : stored.pixels())
    for (float* channel : {&pixel.r, &pixel.g, &pixel.b, &pixel.a})
      *channel = static_cast<float>(reference::emulate_framebuffer_store(precision, *channel));
  return stored;
}

CaseEvaluation evaluate_case(const image::Image& reference, const image::Image& test, Precision precision,
                             const testfile::Expectation& expectation, metrics::FlipEvaluator& flip) {
  CaseEvaluation evaluation;
  metrics::NumericMetrics numeric = metrics::numeric_metrics(reference, test);
  metrics::NumericMetrics stored = metrics::numeric_metrics(stored_reference(reference, precision), test);
  evaluation.flip_map = flip.ldr(metrics::display_linear(reference), metrics::display_linear(test));
  evaluation.metrics[testfile::Metric::max_abs] = numeric.max_abs;
  evaluation.metrics[testfile::Metric::mean_abs] = numeric.mean_abs;
  evaluation.metrics[testfile::Metric::rmse] = numeric.rmse;
  evaluation.psnr = numeric.psnr;
  evaluation.metrics[testfile::Metric::flip_mean] = metrics::summarize(evaluation.flip_map).mean;
  evaluation.metrics[testfile::Metric::stored_max_abs] = stored.max_abs;
  evaluation.census = metrics::non_finite_census(reference, test);

  std::string& explanation = evaluation.explanation;
  for (const testfile::Bound& bound : expectation.bounds) {
    double value = evaluation.metrics[bound.metric];
    if (value <= bound.limit) continue;
    explanation += std::string(testfile::metric_name(bound.metric)) + " " + number(value) + " > " +
                   number(bound.limit) + " (bound at line " + std::to_string(bound.line) + ")";
    if (bound.metric == testfile::Metric::max_abs)
      explanation += ", at (" + std::to_string(numeric.max_abs_x) + ", " + std::to_string(numeric.max_abs_y) + ") " +
                     "RGBA"[numeric.max_abs_channel];
    explanation += "\n";
  }

  std::size_t count = 0;
  std::string where;
  switch (expectation.non_finite) {
    case testfile::NonFiniteRule::reference:
      where = first_violation(
          reference, test, [](float r, float t) { return std::isfinite(r) && !std::isfinite(t); }, count);
      if (count > 0)
        explanation += std::to_string(count) + " values non-finite where the reference is finite; " + where + "\n";
      break;
    case testfile::NonFiniteRule::forbid:
      where = first_violation(
          reference, test, [](float, float t) { return !std::isfinite(t); }, count);
      if (count > 0) explanation += std::to_string(count) + " non-finite values (non-finite: forbid); " + where + "\n";
      break;
    case testfile::NonFiniteRule::match:
      where = first_violation(
          reference, test, [](float r, float t) { return value_class(r) != value_class(t); }, count);
      if (count > 0)
        explanation +=
            std::to_string(count) + " values whose NaN/Inf class differs from the reference's; " + where + "\n";
      break;
  }

  evaluation.precision_holds = explanation.empty();
  if (!explanation.empty()) {
    evaluation.status = CaseStatus::fail;
  } else {
    evaluation.status = expectation.divergence ? CaseStatus::expected_divergence : CaseStatus::pass;
  }
  return evaluation;
}

}  // namespace mpshade::conformance
