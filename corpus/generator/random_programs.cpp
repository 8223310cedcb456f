// corpus/generated/: seeded random programs of 5 to 200 operations, valid for gl12 and terminating, mostly
// isl: FB statements, channel masks, varying variables, texture reads, lighting, compositing, colour
// matrices, lookup tables, uniform repeat and if, and (on the quad) varying ifs nested up to 3 deep.
//
// Program i is drawn from Random(seed_base + i) alone (or, when that draw has a dead statement, from the
// next seed of its own sequence), so one program changes only when its own code
// path does. The error model tracks every statement (corpus_case.h); to keep its bounds meaningful the
// generator keeps gains ≤ 1.5 (lookup slopes, matrices). Every statement must be live (corpus/README.md,
// "Programs that matter"), so FB is overwritten whole only by its first statement; later new values are mixed
// into it. Varying conditions always test a freshly drawn ramp (s or t) against k/16
// after saving FB, and each branch restores it first: the tested value is one store from exact and at
// least 1/64 from the threshold, so no pixel changes branch at any precision.
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/support/internal_error.h"
#include "corpus/generator/corpus_case.h"
#include "corpus/generator/force_check.h"

namespace mpshade::corpus {

namespace {

constexpr std::uint64_t seed_base = 0x5EED'0000;
constexpr int program_count = 560;
constexpr double lighting_high = 0.8 + 0.5 + 0.15;  // the largest channel sum of the lights below

const std::vector<std::string> textures = {"ramp", "checker", "grid", "noise", "bricks", "white"};
const std::vector<std::string> masks = {"r", "g", "b", "a", "rgb", "rg", "gb", "ba"};
const std::vector<std::string> off_quad_geometries = {"sphere", "torus", "cube", "cylinder", "plane"};

struct Context {
  Random& random;
  TrackedShader& shader;
  bool isl_plus;
  bool lit;            // the scene has lights: lighting leaves are allowed
  bool varying_ifs;    // the quad: conditions on known ramp values
  int operations = 0;  // executed FB operations so far
  int depth = 0;       // varying if nesting
  int next_variable = 0;
  std::vector<std::vector<Operand>> scopes;  // varying variables visible here, innermost last
  bool simple_only = false;                  // a repeat body: one operation per statement, so its count is exact
};

// No program executes more operations than this (a repeat's body counts once per iteration).
constexpr int operation_limit = 200;
// A compound statement (if, varying if) executes at most this many operations.
constexpr int compound_operations = 16;

Expression random_colour(Random& random, double low, double high) {
  return constant_colour(random.dyadic(low, high), random.dyadic(low, high), random.dyadic(low, high),
                         random.dyadic(low, high));
}

// A value computed in the pass: constant, texture (maybe with a matrix), lighting, or a variable.
Operand random_leaf(Context& context) {
  Random& random = context.random;
  int kind = random.below(context.lit ? 10 : 8);
  std::vector<Operand> visible;
  for (const auto& scope : context.scopes) visible.insert(visible.end(), scope.begin(), scope.end());
  if (kind < 3) return leaf(random_colour(random, 0, 1));
  if (kind < 5) return drawn(embedded::texture(random.pick(textures)));
  if (kind == 5) {
    Expression matrix = embedded::call("scale", {random.dyadic(0.5, 2), random.dyadic(0.5, 2), 1}) *
                        embedded::call("translate", {random.dyadic(0, 1), random.dyadic(0, 1), 0});
    return drawn(embedded::texture(random.pick(textures), matrix));
  }
  if (kind < 8) {
    if (!visible.empty()) return random.pick(visible);
    return leaf(Expression(random.dyadic(0, 1)));
  }
  // The lights (generate_random_programs) sum to at most 0.8 + 0.5 + 0.15 per channel: diffuse() and
  // specular() reach that in isl+, where nothing clamps them.
  if (kind == 8) return drawn(embedded::diffuse(), 0, lighting_high);
  return drawn(embedded::specular(random.pick(std::vector<double>{2, 8, 20})), 0, lighting_high);
}

void random_statements(Context& context, int budget);

// FB = operand, unless that would throw away every statement before it: a whole-FB overwrite makes them dead
// (nothing they did can reach the image), so past the first statement the new value is mixed into FB instead —
// blend(FB, v) for a constant or variable in isl (a convex mix, gains ≤ 1), FB += v in isl+ (blend's gains
// hold on [0,1] only), FB *= a drawn built-in (isl composites those by arithmetic only). A masked assign
// replaces some channels only and stays.
template <typename MaskFor>
void overwrite(Context& context, const Operand& operand, const MaskFor& mask_for) {
  std::string mask = mask_for(operand);
  if (context.operations == 0 || !mask.empty()) {
    context.shader.assign(operand, mask);
  } else if (operand.drawn) {
    context.shader.combine(AssignOp::multiply, operand);
  } else if (context.isl_plus) {
    context.shader.combine(AssignOp::add, operand);
  } else {
    context.shader.fb_function("blend", operand);
  }
}

// One statement (or compound) chosen by weight; counts its operations.
void random_statement(Context& context) {
  Random& random = context.random;
  TrackedShader& shader = context.shader;
  // A mask applies to constants and variables only (isl writes a drawn built-in to all of FB); it is
  // chosen here and dropped below for a drawn operand, so the random stream does not depend on it.
  std::string chosen_mask = random.chance(0.3) ? random.pick(masks) : "";
  auto mask_for = [&](const Operand& operand) { return operand.drawn ? std::string() : chosen_mask; };
  // isl+ values may grow without the clamps: above 2, shrink before anything else.
  if (context.isl_plus && (shader.fb_high() > 2 || shader.fb_low() < -1)) {
    shader.combine(AssignOp::multiply, leaf(Expression(0.25), 0.25, 0.25));
    ++context.operations;
    return;
  }
  int kind = random.below(100);
  if (kind < 18) {
    overwrite(context, random_leaf(context), mask_for);
  } else if (kind < 50) {
    static const std::vector<AssignOp> ops = {AssignOp::add, AssignOp::subtract, AssignOp::multiply};
    AssignOp op = random.pick(ops);
    Operand operand = random_leaf(context);
    if (op == AssignOp::add || op == AssignOp::subtract) {
      // Small addends keep isl values off the clamps half the time, so the clamp is not all they test.
      if (random.chance(0.5)) operand = leaf(random_colour(random, 0, 0.25), 0, 0.25);
    }
    shader.combine(op, operand, mask_for(operand));
  } else if (kind >= 56 && kind < 75 && context.isl_plus) {
    // blend, over, under, transform and lookup have the gains of corpus_case.h only on [0,1] values.
    shader.combine(AssignOp::multiply, leaf(random_colour(random, 0, 1)), chosen_mask);
  } else if (kind < 56) {
    if (context.isl_plus) {
      shader.combine(AssignOp::divide, leaf(Expression(2), 0.5, 0.5), chosen_mask);
    } else {
      shader.combine(AssignOp::multiply, leaf(Expression(0.5), 0.5, 0.5), chosen_mask);  // isl has no FB /=
    }
  } else if (kind < 66) {
    static const std::vector<std::string> functions = {"blend", "over", "under"};
    // isl composites FB with a variable or a uniform value, not a drawn built-in.
    Operand operand = random_leaf(context);
    if (operand.drawn) operand = leaf(random_colour(random, 0, 1));
    shader.fb_function(random.pick(functions), operand);
  } else if (kind < 71) {
    // A colour matrix with gain ≤ 1: each output channel a convex mix of the inputs.
    double a = random.dyadic(0, 1), b = 1 - a;
    const std::array<double, 16> rows = {a, b, 0, 0, b, a, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    shader.transform(embedded::call("matrix", std::vector<Expression>(rows.begin(), rows.end())), rows);
  } else if (kind < 75) {
    // A monotone lookup table of 4–16 entries with slope ≤ 1.5.
    int size = random.between(4, 16);
    std::vector<Expression> entries;
    double value = 0, slope = 0, previous = 0;
    for (int i = 0; i < size; ++i) {
      double step = i == 0 ? random.dyadic(0, 0.25) : random.uniform(0, 1.5) / (size - 1);
      value = std::fmin(1.0, value + step);
      value = std::round(value * 64) / 64;
      if (i > 0) slope = std::fmax(slope, (value - previous) * (size - 1));
      previous = value;
      entries.emplace_back(value);
    }
    std::string name = "table" + std::to_string(context.next_variable++);
    Expression table = shader.declare_table(BaseType::float_, name, entries);
    shader.lookup(table, std::fmax(slope, 1.0), 1);
  } else if (kind < 83) {
    Operand saved = shader.save("v" + std::to_string(context.next_variable++));
    context.scopes.back().push_back(saved);
  } else if (kind < 88 && !context.simple_only &&
             context.operations + 4 * 3 <= operation_limit) {  // at most 4 iterations of 3 statements
    int count = random.between(2, 4);
    int body = random.between(1, 3);
    // The body is drawn from its own copy of the random state, so each replay of it for the error
    // model (TrackedShader::repeat) draws the same statements that were written.
    const Random body_random = random;
    random.next();
    shader.repeat(count, [&] {
      Random replay = body_random;
      Context inner{replay,
                    shader,
                    context.isl_plus,
                    context.lit,
                    context.varying_ifs,
                    context.operations,
                    context.depth,
                    context.next_variable,
                    context.scopes,
                    true};
      inner.scopes.emplace_back();  // a repeat body declares nothing visible afterwards
      random_statements(inner, body);
      context.operations = inner.operations;  // once per execution of the body
      context.next_variable = std::max(context.next_variable, inner.next_variable);
    });
    return;
  } else if (kind < 92 && !context.simple_only && context.operations + compound_operations <= operation_limit) {
    bool holds = random.chance(0.5);
    shader.begin_if(holds ? Expression(1) > 0.5 : Expression(0) > 0.5);
    context.scopes.emplace_back();
    random_statements(context, random.between(1, 3));
    context.scopes.pop_back();
    shader.end_if();
    return;
  } else if (context.varying_ifs && context.depth < 3 && !context.simple_only &&
             context.operations + compound_operations <= operation_limit) {
    // save FB, draw a ramp, test it, restore FB in each branch.
    Operand keep = shader.save("keep" + std::to_string(context.next_variable++));
    bool along_t = random.chance(0.5);
    if (along_t) {
      shader.assign(
          drawn(embedded::texture("ramp", embedded::call("matrix", {0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}))));
    } else {
      shader.assign(drawn(embedded::texture("ramp")));
    }
    double threshold = random.between(1, 15) / 16.0;
    shader.begin_if(random.chance(0.5) ? fb_channel(0) > threshold : fb_channel(0) <= threshold);
    ++context.depth;
    for (bool branch : {true, false}) {
      if (!branch) {
        if (random.chance(0.3)) break;  // no else
        shader.begin_else();
      }
      context.scopes.emplace_back();
      context.scopes.back().push_back(keep);
      shader.assign(keep);
      random_statements(context, random.between(1, 4));
      context.scopes.pop_back();
    }
    --context.depth;
    shader.end_if();
    context.operations += 2;
    return;
  } else {
    overwrite(context, random_leaf(context), mask_for);
  }
  ++context.operations;
}

void random_statements(Context& context, int budget) {
  int target = context.operations + budget;
  while (context.operations < target) random_statement(context);
}

// One program, drawn from `seed` alone.
struct Program {
  std::unique_ptr<TrackedShader> shader;
  Case test;
};
Program random_program(int i, std::uint64_t seed) {
  {
    Random random(seed);
    bool isl_plus = random.chance(0.15);
    bool on_quad = random.chance(0.6);
    std::string geometry = on_quad ? "quad" : random.pick(off_quad_geometries);
    bool lit = !on_quad || random.chance(0.3);
    // 5 to 200 operations, log-uniform: many short programs, some long ones.
    int operations = static_cast<int>(std::round(5 * std::pow(40.0, random.uniform(0, 1))));
    auto owned = std::make_unique<TrackedShader>("generated" + std::to_string(i), isl_plus);
    TrackedShader& shader = *owned;
    Context context{random, shader, isl_plus, lit, on_quad, 0, 0, 0, {}, false};
    context.scopes.emplace_back();
    shader.assign(random_leaf(context));  // FB starts from a leaf, not the background
    ++context.operations;
    random_statements(context, operations - 1);
    std::vector<std::string> lights;
    if (lit) {
      lights.push_back("distant:" + std::to_string(random.between(-2, 2)) + "," +
                       std::to_string(random.between(-2, 2)) + ",2:0.8,0.8,0.7");
      if (random.chance(0.5)) lights.emplace_back("point:1,2,3:0.4,0.3,0.5");
      if (random.chance(0.5)) lights.emplace_back("ambient:0.1,0.1,0.15");
    }
    // The last statement multiplies by the ramp, so that a program whose colours happen to be nearly uniform
    // still draws an image with structure (an isl+ value outside [0,1] is left alone: see ErrorBudget).
    if (shader.fb_low() >= 0 && shader.fb_high() <= 1)
      shader.combine(AssignOp::multiply, drawn(embedded::texture("ramp")));
    Case test = make_case("program_" + std::to_string(context.operations) + "ops_" + geometry,
                          "seeded random program " + std::to_string(i) + " (seed " + std::to_string(seed) +
                              "): " + std::to_string(context.operations) + " operations on the " + geometry +
                              (isl_plus ? ", isl+" : ", isl"),
                          shader, isl_plus, geometry, operations > 100 ? "16x16" : "32x32");
    test.file.lights = lights;
    return Program{std::move(owned), std::move(test)};
  }
}

}  // namespace

void generate_random_programs(Category& category) {
  // Per construct: its uses in the first draw of every program, and how many of them are live there.
  std::map<std::string, std::pair<int, int>> first_draws;
  int dead_redraws = 0, weak_redraws = 0, draws = 0;
  std::map<std::string, int> weak_by_rule;
  for (int i = 0; i < program_count; ++i) {
    // Only programs whose every statement is live (corpus/README.md, "Programs that matter") and that the
    // corpus lint finds nothing in (their argued bounds below the image's signal, no blank or trivial image)
    // are kept: any other program is drawn again from the next seed of its own sequence
    // seed_base + i + k·2³², so each program still depends on its own seeds alone.
    for (std::uint64_t attempt = 0;; ++attempt) {
      MPSHADE_ASSERT(attempt < 1000, "no live random program with force in 1000 draws");
      ++draws;
      Program program = random_program(i, seed_base + static_cast<std::uint64_t>(i) + (attempt << 32));
      if (attempt == 0) {
        for (const TrackedShader::StatementUse& use : program.shader->statement_uses()) {
          first_draws[use.construct].first += 1;
          first_draws[use.construct].second += use.live ? 1 : 0;
        }
      }
      if (program.shader->dead_statements() > 0) {
        ++dead_redraws;
        continue;
      }
      auto findings = force_check().findings(program.test);
      if (!findings.empty()) {
        ++weak_redraws;
        ++weak_by_rule[findings.front().rule];
        continue;
      }
      category.add(std::move(program.test));
      break;
    }
  }
  std::printf("generated: %d programs kept from %d draws (%d redrawn for a dead statement, %d for a lint finding:",
              program_count, draws, dead_redraws, weak_redraws);
  for (const auto& [rule, count] : weak_by_rule) std::printf(" %s %d", rule.c_str(), count);
  std::printf(")\n");
  std::printf("  live share per construct in the first draws (uses that can change the image):\n");
  for (const auto& [construct, counts] : first_draws)
    std::printf("    %-16s %5d of %5d (%.0f%%)\n", construct.c_str(), counts.second, counts.first,
                100.0 * counts.second / counts.first);
}

}  // namespace mpshade::corpus
