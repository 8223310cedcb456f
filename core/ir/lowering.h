// The lowering's shared part (lower_ast.h's lower_shader): the Lowerer, one class whose member functions are
// defined by job, each job one file: lower_values.cpp (partial evaluation: uniform and parameter values, the
// environment), lower_math.cpp (varying values, isl+ math legalised into what the IR computes), lower_lighting.cpp
// (lighting terms and the light shaders' lights), lower_statements.cpp (statements, relations, assignments).
// Internal to core/ir: nothing outside the lowering includes it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "core/ir/lower_ast.h"
#include "core/ir/shader_builder.h"
#include "core/lang/builtins.h"
#include "core/pass/user_table.h"
#include "core/support/internal_error.h"
#include "core/support/user_error.h"

namespace mpshade::ir::lowering {

using namespace lang::ast;
using lang::BaseType;
using lang::BuiltinFunction;
using lang::DataClass;
using lang::Value;

// A user error at a source range: unwinds the lowering to lower_shader, which reports it.
struct LoweringFailure {
  lang::SourceRange range;
  std::string message;
};

[[noreturn]] inline void fail(const lang::SourceRange& range, std::string message) {
  throw LoweringFailure{range, std::move(message)};
}

// A uniform or parameter value. Uniform: `current` is the value. Parameter: `current` is its value at the
// lowering's parameter values and `compute` recomputes it from any parameter values (seed 002's symbolic
// parameter expressions, as closures over the already-lowered operands).
struct Operand {
  Value current;
  std::function<Value(const ParameterValues&)> compute;  // null for uniform values
  bool is_parameter() const { return static_cast<bool>(compute); }
  Value at(const ParameterValues& values) const { return compute ? compute(values) : current; }
};

inline Operand uniform(Value value) { return Operand{std::move(value), nullptr}; }

// Applies `f` to operands: a uniform result when every operand is uniform, else a parameter closure.
inline Operand lift(std::vector<Operand> operands, std::function<Value(const std::vector<Value>&)> f) {
  std::vector<Value> currents;
  bool parameter = false;
  for (const Operand& operand : operands) {
    currents.push_back(operand.current);
    parameter = parameter || operand.is_parameter();
  }
  Value current = f(currents);
  if (!parameter) return uniform(std::move(current));
  auto shared = std::make_shared<std::vector<Operand>>(std::move(operands));
  return Operand{std::move(current), [shared, f = std::move(f)](const ParameterValues& values) {
                   std::vector<Value> at;
                   for (const Operand& operand : *shared) at.push_back(operand.at(values));
                   return f(at);
                 }};
}

inline pass::Colour colour_of(const Value& value) {
  Value c = lang::convert_value(value, BaseType::color);
  return {c.numbers[0], c.numbers[1], c.numbers[2], c.numbers[3]};
}

inline pass::Colour clamped(pass::Colour c) {
  for (double& x : c) x = std::clamp(x, 0.0, 1.0);
  return c;
}

inline scene::Matrix4 matrix_of(const Value& value) {
  scene::Matrix4 m;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m[i][j] = value.numbers[static_cast<std::size_t>(i) * 4 + static_cast<std::size_t>(j)];
  }
  return m;
}

// normalize() of a varying colour divides by max(length, this): the reciprocal table needs a domain without 0.
constexpr double shortest_normalized_length = 0.125;

inline pass::Comparison comparison_of(BinaryOp op, bool swapped) {
  switch (op) {
    case BinaryOp::less: return swapped ? pass::Comparison::greater : pass::Comparison::less;
    case BinaryOp::less_equal: return swapped ? pass::Comparison::greater_equal : pass::Comparison::less_equal;
    case BinaryOp::greater: return swapped ? pass::Comparison::less : pass::Comparison::greater;
    case BinaryOp::greater_equal: return swapped ? pass::Comparison::less_equal : pass::Comparison::greater_equal;
    case BinaryOp::equal: return pass::Comparison::equal;
    case BinaryOp::not_equal: return pass::Comparison::not_equal;
    default: MPSHADE_UNREACHABLE("not a comparison");
  }
}

class Lowerer {
 public:
  Lowerer(const lang::TypedProgram& program, const lang::SourceManager& sources, const LoweringInputs& inputs)
      : program_(program),
        sources_(sources),
        inputs_(inputs),
        builder_(program.dialect == lang::Dialect::isl, inputs.saved_one_pass_variables, inputs.drawable_in_one_pass),
        builder_clamps_(program.dialect == lang::Dialect::isl) {}

  LoweredShader run();

 private:
  // ---------------------------------------------------------------- environment
  struct Binding {
    std::optional<Operand> value;  // uniform and parameter variables
    std::string varying_name;      // varying variables: the builder's variable name
    int varying_depth = 0;         // varying conditionals and loops open where it was declared
  };

  void bind_shader_argument(const VarDecl& parameter);

  Binding* slot(const lang::ast::Symbol* symbol);

  // A parameter value taken at its current value because the pass list depends on it.
  const Operand& fixed(const Operand& operand, const lang::SourceRange& range, const char* what);

  pass::SourceOrigin origin(const lang::SourceRange& range);

  void spend(const lang::SourceRange& range);

  // ---------------------------------------------------------------- uniform and parameter values
  Operand predefined(const VariableRef& ref);

  Operand evaluate(const Expr& expr);

  static Value checked(std::variant<Value, std::string> result, const lang::SourceRange& range);

  Operand index(const Index& index);

  Operand call(const Call& call);

  // Inlines a user function: binds its formals, runs its body, and returns the value of its return
  // statement (uniform and parameter functions) — varying functions write FB through the builder.
  Operand call_function(const FunctionDef& function, const Call& call);

  // ---------------------------------------------------------------- varying values
  int hidden_parameter(std::string description, const lang::SourceRange& range,
                       std::function<pass::Colour(const ParameterValues&)> compute);

  // A uniform or parameter value drawn as a constant colour (clamped to [0, 1] in isl).
  NodeId constant_colour(const Operand& operand, bool clamps, const lang::SourceRange& range);

  std::string table_name(const Expr& expr) const;

  int lookup_table(const Expr& table_expr);

  scene::Matrix4 matrix_argument(const Expr& expr);

  std::string string_argument(const Expr& expr);

  NodeId varying_builtin(const Call& call);

  // ---------------------------------------------------------------- lights
  // The light a lightnum argument names: floor(n) (spec: lights are numbered from 0), also when no light has
  // that number, so that lighting() can give black for it.
  int light_number(const Expr& argument);

  // setupLight(n) as a statement: configures direct light n for runDiffuse and runSpecular (and sets
  // lightVector to its placement, which is all a surface shader can do with it here).
  void setup_light(const Call& call);

  // runDiffuse and runSpecular light along the vector setupLight() set: gl12's lighting pass computes the
  // light direction per fragment from the light's placement, so any other vector cannot be drawn.
  void require_configured_light_vector(const Call& call, const Expr& vector);

  // The number of lights of `term`'s kind, when the scene is known.
  std::optional<double> light_count(pass::LightingTerm term) const;

  NodeId lighting_leaf(pass::LightingTerm term, double exponent, const pass::LightSelection& lights);

  // ambient(), diffuse(), specular(e) over every light of the term's kind (number nullopt) or light `number`
  // alone (refrender/README.md, "Lighting"). Without light shaders that is one lighting leaf; a light with a
  // light shader contributes its own term (core/ir/README.md, "Light shaders").
  NodeId lighting(const lang::SourceRange& range, pass::LightingTerm term, double exponent, std::optional<int> number);

  // isl+ math on varying colours (core/select/README.md, "isl+ math"): what blend arithmetic computes exactly
  // (abs, clamp, mix) is built from it; smooth functions of one varying argument become Function nodes, which
  // core/select computes through a lookup table over the argument's value range.
  NodeId varying_math(const Call& call);

  // "2.2" for a colour whose channels agree, else "(1 2 3 4)": how a fixed argument reads in a table's name.
  static std::string colour_text(const Value& value);

  // dot(a, b) = a.r·b.r + a.g·b.g + a.b·b.b (rgb only, as lang::evaluate_builtin): one multiply blend, then one
  // colour matrix whose first three rows are ones sums the channels into every column, which is how a varying
  // float is held (all four channels equal). alpha_one: alpha is 1 instead, for a divisor that must keep alpha.
  NodeId dot_product(NodeId a, NodeId b, bool alpha_one);

  // length(v) = sqrt(dot(v, v)): the sum of squares (each square a product of two copies of one tree, which the
  // range analysis knows is ≥ 0) through the sqrt table. at_least: the sum of squares is raised to that first.
  NodeId length_of(const Expr& v, bool alpha_one, double at_least = 0);

  // normalize(v) = v.rgb / length(v), alpha kept: a Divide by the length with alpha 1. The sum of squares is
  // raised to 2^-6 first (a length of at least 1/8) so the reciprocal table has a finite domain: vectors
  // shorter than 1/8 come out as 8·v instead (the reference divides by their length; at 0 it has no value).
  NodeId normalized(const Expr& v);

  // A varying float read from channel k of a varying colour: a colour matrix copies channel k into all four.
  NodeId channel_of(NodeId colour, int k);

  // Whether an expression reads a per-pixel value (FB, a varying variable, a per-pixel built-in). A
  // varying-typed expression that does not (isl+: color(.1, .1, .1, 1) converted argument by argument) is
  // one uniform or parameter colour.
  static bool depends_on_pixel(const Expr& expr);

  // The tree of a varying expression (reads FB's current value where the expression names FB).
  NodeId varying(const Expr& expr);

  // The channel index of c[k] (floor(k), 0 red … 3 alpha): uniform, since gl12 picks the channel at compile time.
  int uniform_channel(const Expr& index);

  // 1 / x of a uniform or parameter divisor as a colour (a per-pixel divisor is a Divide node instead).
  NodeId reciprocal(const Expr& divisor);

  // ---------------------------------------------------------------- statements
  void declare(const VarDecl& declaration);

  void assign_varying_variable(const std::string& name, const Expr& value, const lang::SourceRange& range);

  // isl+: v = tree. Keep FB, compute the tree in FB, save it as v, put FB back. The tree is built after FB is
  // kept, so an FB it reads is still FB's value.
  void compute_into_variable(const std::string& name, const std::function<NodeId()>& tree,
                             const lang::SourceRange& range);

  // Saves FB in a fresh temporary variable and returns its name.
  std::string keep_framebuffer(const lang::SourceRange& range);

  // v op= e on a varying variable (isl+): v = v op e. (Channel masks v.C apply to FB only: the checker says so.)
  void update_varying_variable(const Binding& binding, const Assign& assign);

  // `old op value` for op= (a uniform or parameter divisor is a multiplication by its reciprocal).
  NodeId combined(NodeId old, AssignOp op, const Expr& value);

  void execute(const Stmt& statement);

  // `return value;` of a shader or varying function: its value becomes FB (nothing to do for FB itself).
  void lower_return_into_framebuffer(const Expr& value, const lang::SourceRange& range);

  void lower_if(const If& branch);

  // FB[ch] op value (or value op FB[ch]), value uniform or parameter; in isl+ also chains of them joined by
  // && and ||, combined left to right into one stencil bit ((a && b) || c; the right operand of each
  // connective must be a single relation).
  Relation varying_relation(const Expr& condition);

  // FB[ch] op value. In isl+ also a relation of varying floats, `e op value` or `e op f` with both varying:
  // when `restore` is given, FB is kept in a temporary whose name goes there, e (or (e − f)/2 + ½, compared
  // with ½) is computed into FB, and the relation reads its channel 0; the caller puts FB back in each branch.
  // `restore` null (a loop's condition, the parts of a compound relation): only FB[ch] op value.
  Relation single_relation(const Expr& condition, std::string* restore = nullptr);

  void assign(const Assign& assign);

  void assign_varying(const Assign& assign, const Expr& target);

  // A uniform or parameter variable (or element) assigned: recompute its binding.
  void store(const Expr& target, AssignOp op, const Operand& value, const lang::SourceRange& range);

  const lang::TypedProgram& program_;
  const lang::SourceManager& sources_;
  const LoweringInputs& inputs_;
  ShaderBuilder builder_;
  std::vector<std::unordered_map<const lang::ast::Symbol*, Binding>> frames_;
  std::map<std::string, Operand> predefined_values_;  // lightVector assigned by a light shader
  std::vector<HiddenParameter> hidden_;
  std::vector<std::string> fixed_uses_;
  std::map<std::pair<std::string, int>, lang::SourceRange> statement_ranges_;
  ParameterValues parameters_;
  std::set<std::string> saved_;  // varying variables that hold a value
  std::vector<std::pair<std::string, std::array<std::vector<double>, 4>>> table_contents_;
  int varying_count_ = 0;
  int varying_depth_ = 0;
  // The direct light setupLight() configured: before any call, light 0 ("the most recent light").
  int configured_light_ = 0;
  std::vector<lang::SourceRange> light_vector_assignments_;
  bool builder_clamps_ = false;
  long long statements_ = 0;
};

}  // namespace mpshade::ir::lowering
