// What every category of the generated corpus shares: a deterministic random source, the error model
// that turns a program's structure into argued per-precision bounds, a shader wrapper that builds ISL
// with the embedded API while tracking that error model, and the category that names, marks and writes
// the test files.
//
// The error model (corpus/README.md, "How bounds are chosen"). The unit of error is one framebuffer
// store of a value v: at rgba8 ≤ 0.5/255 (round to the nearest k/255), at fp16 < 2⁻¹⁰·|v| (binary16
// rounded toward zero keeps 11 significant bits: an ulp is at most 2⁻¹⁰ of the value), at fp32 2⁻²⁴·|v|.
// A program's result carries at most `units` such errors, where the generator counts them from the
// statements it writes, never from a run:
//   - every FB statement (and every save of FB into a varying variable, a texture copy) stores its
//     result; the compiler spends at most `stores_per_statement` rounding stores on one statement (the
//     operation's pass and, where an operand has to be materialised first, its copy);
//   - an operation passes on the errors of its operands multiplied by its gain (the largest partial
//     derivative over the values it can see): 1 for + − * blend and clamps on [0,1] values, 2 for over
//     and under (the alpha channel multiplies), the row-sum norm for transform, the slope for lookup;
//   - a varying if or while keeps the worse of its paths (each pixel takes one).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/lang/embedded/shader_builder.h"
#include "core/testfile/test_file.h"

namespace mpshade::corpus {

namespace embedded = lang::embedded;
using embedded::Expression;
using lang::BaseType;
using lang::DataClass;
using lang::ast::AssignOp;

// splitmix64: fully specified, so the corpus is the same on every compiler and standard library (the
// std distributions are not).
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  int below(int bound);                     // uniform in [0, bound)
  int between(int low, int high);           // uniform in [low, high]
  double uniform(double low, double high);  // uniform in [low, high)
  bool chance(double probability);
  // A value in [low, high] on a grid of 1/64: short spellings, exact in binary16 and binary32.
  double dyadic(double low, double high);
  template <typename T>
  const T& pick(const std::vector<T>& items) {
    return items[static_cast<size_t>(below(static_cast<int>(items.size())))];
  }

 private:
  std::uint64_t state_;
};

inline constexpr double stores_per_statement = 2;     // rounding stores one FB statement may cost
inline constexpr double rgba8_unit = 0.5 / 255;       // one rgba8 store, round to nearest
inline constexpr double rgba8_read_back = 1.0 / 255;  // llvmpipe's read-back of a level, as the issue states
inline constexpr double fp16_relative = 1.0 / 1024;   // 2⁻¹⁰: one binary16 store, round toward zero
// The fp32 bound for isl: binary32 rounding (2⁻²⁴ per operation) and GL's interpolation and
// lighting arithmetic stay far below it for the few hundred operations of a test.
inline constexpr double fp32_isl_bound = 1e-4;

// The structure-derived error of a program's result, in store units, and what the values can reach.
struct ErrorBudget {
  double units = 1;                // rounding stores reaching the result, weighted by gains
  double magnitude = 1;            // bound on |value| of anything stored (1 in isl)
  bool leaves_unit_range = false;  // isl+: some stored value lies outside [0,1] (rgba8 cannot hold it)
  // isl+: a value outside [0,1] is read by a later statement (an earlier FB, or an operand): rgba8 clamps it
  // where the reference does not, and the difference can travel anywhere; when false, only the result leaves
  // [0,1], and clamp(result) is 1-Lipschitz, so rgba8 is within the usual budget of store(reference).
  bool clamped_before_result = false;
  // isl+: the last statement combined FB with a constant outside [0,1], which rgba8 may clamp before the
  // operation (a blend constant is clamped) or not: the largest difference the two can make to the clamped
  // result (TrackedShader::combine derives it), added to rgba8's stored-max-abs. 0 when nothing was clamped.
  double operand_clamp_loss = 0;
};

// The per-precision expectations the error model gives (formulas in corpus_case.cpp and README.md).
std::array<std::optional<testfile::Expectation>, 3> argued_expectations(const ErrorBudget& budget);
testfile::Bound bound(testfile::Metric metric, double limit);  // limit rounded up to two digits
testfile::Expectation expectation(std::vector<testfile::Bound> bounds,
                                  testfile::NonFiniteRule non_finite = testfile::NonFiniteRule::reference,
                                  std::optional<std::string> divergence = std::nullopt);

// The statements (ids given by TrackedShader in the order they are written) a value depends on.
using Dependencies = std::set<int>;

// An operand of an FB statement: its ISL expression and the error it brings.
struct Operand {
  Expression value;
  double low = 0, high = 1;   // the interval its channels lie in
  double units = 0;           // 0: computed in the pass itself (constant, texture, lighting); a variable: its units
  bool drawn = false;         // a geometry-pass built-in (texture, lighting): isl assigns it to all of FB only
  bool varies = false;        // may differ between pixels: drawn built-ins, variables saved from a varying FB
  Dependencies dependencies;  // a variable: the statements its value depends on (its save among them)
  // A constant colour whose channels are known (R, G, B, A); empty otherwise. With it, rgba8's clamp of an
  // operand outside [0,1] is bounded channel by channel (ErrorBudget::operand_clamp_loss).
  std::vector<double> constant_channels = {};
};
// An operand computed in the pass, with values in [low, high]: a constant or a variable's value.
Operand leaf(const Expression& value, double low = 0, double high = 1);
// A geometry-pass built-in (texture, project, environment, ambient, diffuse, specular) as an operand.
Operand drawn(const Expression& value, double low = 0, double high = 1);

// A surface shader under construction with its error model: every statement goes through here, so the
// budget always describes exactly the source that is written.
class TrackedShader {
 public:
  TrackedShader(std::string name, bool isl_plus);

  embedded::ShaderBuilder& builder() { return builder_; }
  Expression parameter(BaseType base, const std::string& name, const Expression& value);
  // uniform BASE NAME[] = {entries}: a lookup table (written once even inside a repeat body).
  Expression declare_table(BaseType base, const std::string& name, const std::vector<Expression>& entries);

  // FB = operand (whole or the channels of `mask`, e.g. "rgb").
  void assign(const Operand& operand, const std::string& mask = "");
  // FB op= operand, op one of + − * (and / by a uniform value).
  void combine(AssignOp op, const Operand& operand, const std::string& mask = "");
  // FB = f(FB, operand) for a built-in that reads FB: blend, over, under (gains in the header comment).
  void fb_function(const std::string& name, const Operand& operand);
  // FB = transform(FB, m): `matrix` spells m (matrix(...), scale(...), ...), `rows` is its value, row-major,
  // from which the gain (the largest column sum of |m|: FB is a row vector) and the interval follow.
  void transform(const Expression& matrix, const std::array<double, 16>& rows);
  // FB = lookup(FB, table) with the table's slope.
  void lookup(const Expression& table, double slope, double magnitude_after);
  // varying color NAME = FB; returns the variable as an operand.
  Operand save(const std::string& name);

  // Control flow (varying on FB[channel] op threshold, or uniform): each path's budget is kept and the
  // worse one wins, which is exact for a varying if and conservative for a uniform one.
  void begin_if(const Expression& condition);
  void begin_else();
  void end_if();
  // A while loop the generator proved to end within `max_iterations` at every pixel, with every value
  // inside the loop in [low, high] (the condition bounds it; a single pass through the body cannot).
  void begin_while(const Expression& condition, int max_iterations, double high = 1, double low = 0);
  void end_while();
  // A repeat with a uniform count: `body` is written once and its budget applied `count` times.
  void repeat(int count, const std::function<void()>& body);

  // When nothing the result depends on varies from pixel to pixel (constants only), appends one statement that
  // makes it vary: FB *= texture("ramp") (FB += it when FB is known to be 0), so that the test's image has
  // spatial structure an executor can get wrong (corpus/README.md, "Every test can fail"). Returns what it
  // appended, for the purpose line, or "" when the result already varies.
  std::string vary_if_constant();
  bool varies() const { return fb_varies_; }

  // Liveness (corpus/README.md, "Programs that matter"): each statement written has an id and a construct
  // name; each FB channel and each saved variable carries the ids its value depends on (a varying or uniform
  // if adds what its condition read, both paths count). A statement is live when the final FB depends on
  // it: only then can it change the image.
  struct StatementUse {
    std::string construct;
    bool live = false;
  };
  std::vector<StatementUse> statement_uses() const;
  int dead_statements() const;

  int statements() const { return statements_; }
  double fb_low() const { return fb_low_; }
  double fb_high() const { return fb_high_; }
  ErrorBudget budget() const;
  std::string source() const { return builder_.source(); }

 private:
  // The FB value after a statement: its error and interval (isl clamps it to [0,1]).
  void set_framebuffer(double units, double low, double high, bool reads_fb = true);
  // An operand read by a statement: outside [0,1] rgba8 may clamp it before it is used. For a constant operand
  // of + − * the loss that clamp can make to the clamped result is derived (ErrorBudget::operand_clamp_loss);
  // otherwise, or once a later statement reads the result, no bound is argued (clamped_before_result).
  void note_operand(const Operand& operand, AssignOp op = AssignOp::assign);
  // The id of the statement being written (a repeat's replays give its body's statements their first ids).
  int statement_id(const std::string& construct);
  Dependencies all_channels() const;
  // FB's channels named by `mask` ("" all) now depend on `dependencies` and on `statement` (and, unless
  // `replaces`, still on what they depended on).
  void depend(const std::string& mask, const Dependencies& dependencies, int statement, bool replaces);

  embedded::ShaderBuilder builder_;
  bool isl_plus_;
  bool emitting_ = true;  // false while a repeat body is replayed for the budget only
  double fb_units_ = 0;
  double fb_low_ = 0, fb_high_ = 0;  // FB starts as the background (0, 0, 0, 0)
  double magnitude_ = 1;
  bool leaves_unit_range_ = false;
  bool clamped_before_result_ = false;
  double operand_clamp_loss_ = 0;  // ErrorBudget::operand_clamp_loss, of statement number loss_statement_
  int loss_statement_ = -1;
  bool fb_varies_ = false;               // FB starts as the background, the same at every pixel
  std::vector<std::string> constructs_;  // by statement id
  int replay_cursor_ = 0;                // the next id while a repeat body is replayed
  std::array<Dependencies, 4> fb_dependencies_;
  int statements_ = 0;
  struct OpenBranch {
    double units_before = 0, low_before = 0, high_before = 0;
    double then_units = 0, then_low = 0, then_high = 0;
    bool varies_before = false, then_varies = false;
    bool condition_varies = false;  // the condition reads a varying FB: pixels take different paths
    std::array<Dependencies, 4> dependencies_before, then_dependencies;
    Dependencies condition;
    bool in_else = false;
    int while_iterations = 0;  // > 0: a while loop
    double while_high = 0, while_low = 0;
  };
  std::vector<OpenBranch> branches_;
  OpenBranch open_branch() const;  // FB's state where a branch or loop begins
};

// One test being put together.
struct Case {
  std::string slug;  // file name stem, [a-z0-9_]
  testfile::TestFile file;
  // For an isl+ result that may leave [0,1] (nothing before it did): rgba8's ordinary expectation, used instead
  // of the divergence when the finished test's reference stays inside [0,1] (Category::add).
  std::optional<testfile::Expectation> rgba8_if_inside = std::nullopt;
};

// A test with the usual shape: one tracked surface shader, expectations from its budget. A shader whose result
// would be the same at every pixel is first made to vary (TrackedShader::vary_if_constant).
Case make_case(std::string slug, std::string purpose, TrackedShader& shader, bool isl_plus,
               std::string geometry = "quad", std::string size = "16x16");

// A category folder: numbers its cases in order, marks every tenth quick, writes them.
class Category {
 public:
  explicit Category(std::string name) : name_(std::move(name)) {}
  void add(Case test);
  const std::string& name() const { return name_; }
  size_t size() const { return cases_.size(); }
  // Writes ROOT/NAME/NNNN_slug.shader_test for each case after removing the folder's old test files.
  void write(const std::string& root) const;

 private:
  std::string name_;
  std::vector<Case> cases_;
};

// The categories, one source file each.
void generate_language(Category& category);
void generate_control(Category& category);
void generate_lighting(Category& category);
void generate_random_programs(Category& category);
void generate_extremes(Category& category);
void generate_stress(Category& category);

// The spec's definition of a math built-in (spec VIII) on numbers, written here from the spec's words so
// that the generator's intervals and NaN/Inf expectations do not come from the code under test.
double spec_math(const std::string& name, const std::vector<double>& arguments);

// Spelling helpers shared by the categories.
Expression constant_colour(double r, double g, double b, double a);
Expression fb_channel(int channel);                                 // FB[channel]
std::string number_slug(double value);                              // 0.25 -> "0p25", for file names
std::string joined(std::initializer_list<std::string_view> parts);  // one allocation for a slug or purpose

}  // namespace mpshade::corpus
