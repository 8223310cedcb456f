// The shared machinery of the corpus generator: random source, error model, tracked shader, category
// writer (corpus_case.h explains the error model).
#include "corpus/generator/corpus_case.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/support/internal_error.h"
#include "corpus/generator/force_check.h"

namespace mpshade::corpus {

// ------------------------------------------------------------------------------------------ Random

std::uint64_t Random::next() {
  state_ += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

int Random::below(int bound) {
  MPSHADE_ASSERT(bound > 0, "Random::below needs a positive bound");
  return static_cast<int>(next() % static_cast<std::uint64_t>(bound));
}

int Random::between(int low, int high) { return low + below(high - low + 1); }

double Random::uniform(double low, double high) {
  return low + (high - low) * static_cast<double>(next() >> 11) * 0x1.0p-53;
}

bool Random::chance(double probability) { return uniform(0, 1) < probability; }

double Random::dyadic(double low, double high) {
  int steps_low = static_cast<int>(std::ceil(low * 64)), steps_high = static_cast<int>(std::floor(high * 64));
  return between(steps_low, steps_high) / 64.0;
}

// ------------------------------------------------------------------------------------ Expectations

testfile::Bound bound(testfile::Metric metric, double limit) {
  // Two significant digits, rounded up, so the files stay readable and the bound never shrinks.
  // Spelled as digits·10^e and read back, so the file shows 0.0021, not 0.0021000000000000003.
  int exponent = static_cast<int>(std::floor(std::log10(limit))) - 1;
  double digits = std::ceil(limit / std::pow(10.0, exponent) - 1e-9);
  char text[48];
  std::snprintf(text, sizeof text, "%.0fe%d", digits, exponent);
  return testfile::Bound{metric, std::strtod(text, nullptr), 0};
}

testfile::Expectation expectation(std::vector<testfile::Bound> bounds, testfile::NonFiniteRule non_finite,
                                  std::optional<std::string> divergence) {
  testfile::Expectation result;
  result.bounds = std::move(bounds);
  result.non_finite = non_finite;
  result.divergence = std::move(divergence);
  return result;
}

std::array<std::optional<testfile::Expectation>, 3> argued_expectations(const ErrorBudget& budget) {
  using testfile::Metric;
  const double magnitude = std::max(1.0, budget.magnitude);
  // fp32: the 1e-4 for a program of up to 100 store units at magnitude 1 (100 · 2⁻²⁴ ≈ 6e-6 of
  // rounding, the rest GL's binary32 interpolation and lighting); longer programs and larger values
  // scale it linearly, as the rounding does.
  const double fp32 = fp32_isl_bound * magnitude * std::max(1.0, budget.units / 100);
  // fp16: each unit is one store rounded toward zero, < 2⁻¹⁰ of the largest value, plus the fp32 part.
  const double fp16 = budget.units * fp16_relative * magnitude + fp32;
  // rgba8: each unit ≤ 0.5/255, the read-back ≤ 1/255, plus the fp32 part.
  const double rgba8 = budget.units * rgba8_unit + rgba8_read_back + fp32;
  std::array<std::optional<testfile::Expectation>, 3> result;
  // A budget as large as every value the test can hold argues nothing (no wrong image of the same range could
  // fail it): the precision declares the loss as a divergence instead, and oracle (b) — the GL image against
  // the pass simulator emulating the precision — is its numeric check.
  auto covering = [](double error) {
    return expectation({}, testfile::NonFiniteRule::reference,
                       "the argued error (" + std::to_string(error).substr(0, 5) +
                           ") covers every value the test holds: oracle (b), the simulator emulating the format, is "
                           "the check");
  };
  result[static_cast<size_t>(Precision::fp32)] = expectation({bound(Metric::max_abs, fp32)});
  result[static_cast<size_t>(Precision::fp16)] =
      fp16 >= magnitude ? covering(fp16) : expectation({bound(Metric::max_abs, fp16)});
  if (!budget.leaves_unit_range && rgba8 >= 1) {
    result[static_cast<size_t>(Precision::rgba8)] = covering(rgba8);
  } else if (!budget.leaves_unit_range) {
    result[static_cast<size_t>(Precision::rgba8)] = expectation({bound(Metric::max_abs, rgba8)});
  } else if (!budget.clamped_before_result) {
    // Only the result leaves [0,1], from operands and earlier values inside it: rgba8 computes the result
    // within the usual budget and clamps it once; clamping is 1-Lipschitz, so against store(reference) (the
    // reference clamped, then rounded: one more half level) the same budget holds.
    // A constant operand outside [0,1] in the last statement adds what clamping it first can change
    // (ErrorBudget::operand_clamp_loss).
    result[static_cast<size_t>(Precision::rgba8)] = expectation(
        {bound(Metric::stored_max_abs, rgba8 + rgba8_unit + budget.operand_clamp_loss)},
        testfile::NonFiniteRule::forbid,
        budget.operand_clamp_loss > 0
            ? "isl+ operand outside [0,1]: rgba8 may clamp it before the operation and clamps the result, the "
              "reference keeps both"
            : "isl+ results outside [0,1] are clamped by the rgba8 store, the reference keeps them");
  } else {
    result[static_cast<size_t>(Precision::rgba8)] =
        expectation({}, testfile::NonFiniteRule::forbid,
                    "isl+ values outside [0,1] are clamped by every rgba8 store, the reference keeps them");
  }
  return result;
}

// ----------------------------------------------------------------------------------- TrackedShader

Operand leaf(const Expression& value, double low, double high) {
  return Operand{value, low, high, 0, false, false, {}};
}
Operand drawn(const Expression& value, double low, double high) { return Operand{value, low, high, 0, true, true, {}}; }

TrackedShader::TrackedShader(std::string name, bool isl_plus)
    // The suffix keeps a shader named after what it tests ("texture", "repeat") clear of built-ins and keywords.
    : builder_(lang::ast::ShaderKind::surface, std::move(name) + "_test"), isl_plus_(isl_plus) {}

Expression TrackedShader::parameter(BaseType base, const std::string& name, const Expression& value) {
  return builder_.parameter(DataClass::parameter, base, name, value);
}

Expression TrackedShader::declare_table(BaseType base, const std::string& name,
                                        const std::vector<Expression>& entries) {
  if (!emitting_) return embedded::variable(name);
  return builder_.declare_array(DataClass::uniform, base, name, entries);
}

namespace {
// rgba8 stores clamp(FB op x); with the constant operand x clamped first it would store clamp(FB op clamp(x)).
// For FB in [low, high] both are piecewise linear in FB with breaks where FB op x or FB op clamp(x) reaches 0
// or 1, so the largest difference is at an end of the interval or at one of those breaks.
double clamp_loss(AssignOp op, double x, double low, double high) {
  const double clamped = std::clamp(x, 0.0, 1.0);
  auto apply = [op](double v, double operand) {
    double value = op == AssignOp::add ? v + operand : op == AssignOp::subtract ? v - operand : v * operand;
    return std::clamp(value, 0.0, 1.0);
  };
  std::vector<double> candidates = {low, high};
  for (double operand : {x, clamped}) {
    for (double edge : {0.0, 1.0}) {
      if (op == AssignOp::add) candidates.push_back(edge - operand);
      if (op == AssignOp::subtract) candidates.push_back(edge + operand);
      if (op == AssignOp::multiply && operand != 0) candidates.push_back(edge / operand);
    }
  }
  double loss = 0;
  for (double v : candidates) {
    if (v < low || v > high) continue;
    loss = std::max(loss, std::fabs(apply(v, x) - apply(v, clamped)));
  }
  return loss;
}
}  // namespace

void TrackedShader::note_operand(const Operand& operand, AssignOp op) {
  if (operand.low >= 0 && operand.high <= 1) return;
  std::vector<double> values = operand.constant_channels;
  if (values.empty() && operand.low == operand.high) values = {operand.low};
  const bool derivable = !values.empty() && !operand.drawn && operand.units == 0 &&
                         (op == AssignOp::add || op == AssignOp::subtract || op == AssignOp::multiply) &&
                         fb_low_ >= 0 && fb_high_ <= 1 && !clamped_before_result_;
  if (!derivable) {
    clamped_before_result_ = true;
    return;
  }
  operand_clamp_loss_ = 0;
  for (double value : values)
    operand_clamp_loss_ = std::max(operand_clamp_loss_, clamp_loss(op, value, fb_low_, fb_high_));
  leaves_unit_range_ = true;      // the operand does, whether or not the result does
  loss_statement_ = statements_;  // the statement about to be counted
}

void TrackedShader::set_framebuffer(double units, double low, double high, bool reads_fb) {
  // A statement that reads FB (every one but FB = x and FB.mask = x, which keep the other channels unchanged)
  // reads what rgba8 stored: outside [0,1], or computed from an operand rgba8 may have clamped, the difference
  // travels. An assignment only passes channels through or replaces them, and clamping commutes with both.
  if (reads_fb) {
    if (operand_clamp_loss_ > 0 && loss_statement_ != statements_) clamped_before_result_ = true;
    if (fb_low_ < 0 || fb_high_ > 1) clamped_before_result_ = true;
  }
  ++statements_;
  if (!isl_plus_) low = std::clamp(low, 0.0, 1.0), high = std::clamp(high, 0.0, 1.0);
  for (const OpenBranch& open : branches_) {
    if (open.while_iterations > 0) high = std::min(high, open.while_high), low = std::max(low, open.while_low);
  }
  fb_units_ = units + stores_per_statement;
  fb_low_ = low, fb_high_ = high;
  if (low == high) fb_varies_ = false;  // isl's clamp made it one value (FB += 1 over a ramp is 1)
  magnitude_ = std::max({magnitude_, std::fabs(low), std::fabs(high)});
  if (low < 0 || high > 1) leaves_unit_range_ = true;
}

int TrackedShader::statement_id(const std::string& construct) {
  if (!emitting_) return replay_cursor_++;
  constructs_.push_back(construct);
  return static_cast<int>(constructs_.size()) - 1;
}

Dependencies TrackedShader::all_channels() const {
  Dependencies all;
  for (const Dependencies& channel : fb_dependencies_) all.insert(channel.begin(), channel.end());
  return all;
}

void TrackedShader::depend(const std::string& mask, const Dependencies& dependencies, int statement, bool replaces) {
  static const std::string channel_names = "rgba";
  for (size_t c = 0; c < 4; ++c) {
    if (!mask.empty() && mask.find(channel_names[c]) == std::string::npos) continue;
    if (replaces) fb_dependencies_[c].clear();
    fb_dependencies_[c].insert(dependencies.begin(), dependencies.end());
    fb_dependencies_[c].insert(statement);
  }
}

std::vector<TrackedShader::StatementUse> TrackedShader::statement_uses() const {
  Dependencies live = all_channels();
  std::vector<StatementUse> uses;
  for (size_t id = 0; id < constructs_.size(); ++id)
    uses.push_back({constructs_[id], live.count(static_cast<int>(id)) > 0});
  return uses;
}

int TrackedShader::dead_statements() const {
  int dead = 0;
  for (const StatementUse& use : statement_uses()) dead += use.live ? 0 : 1;
  return dead;
}

namespace {
Expression target_of(embedded::ShaderBuilder& builder, const std::string& mask) {
  return mask.empty() ? builder.fb() : builder.fb_channels(mask);
}
double largest(double low, double high) { return std::max(std::fabs(low), std::fabs(high)); }
}  // namespace

void TrackedShader::assign(const Operand& operand, const std::string& mask) {
  MPSHADE_ASSERT(mask.empty() || !operand.drawn, "isl assigns a geometry-pass built-in to all of FB only");
  // No note_operand: what FB = x stores is x itself, clamped as store(reference) is.
  if (emitting_) builder_.assign(target_of(builder_, mask), operand.value);
  fb_varies_ = mask.empty() ? operand.varies : fb_varies_ || operand.varies;
  depend(mask, operand.dependencies, statement_id(mask.empty() ? "FB = x" : "FB.mask = x"), true);
  // A mask keeps the other channels: the interval and error of both.
  if (mask.empty()) {
    set_framebuffer(operand.units, operand.low, operand.high, false);
  } else {
    set_framebuffer(std::max(operand.units, fb_units_), std::min(operand.low, fb_low_),
                    std::max(operand.high, fb_high_), false);
  }
}

void TrackedShader::combine(AssignOp op, const Operand& operand, const std::string& mask) {
  MPSHADE_ASSERT(mask.empty() || !operand.drawn, "isl combines a geometry-pass built-in into all of FB only");
  if (emitting_) builder_.assign(target_of(builder_, mask), op, operand.value);
  // FB /= d is FB × 1/d (the lowering's own rule): the operand's interval is the reciprocal's, and it is the
  // reciprocal that rgba8 may clamp.
  note_operand(operand, op == AssignOp::divide ? AssignOp::multiply : op);
  fb_varies_ = fb_varies_ || operand.varies;
  depend(
      mask, operand.dependencies,
      statement_id(std::string("FB") + (mask.empty() ? "" : ".mask") + " " + lang::ast::assign_op_spelling(op) + " x"),
      false);
  double low = 0, high = 0, units = 0;
  switch (op) {
    case AssignOp::add:
      low = fb_low_ + operand.low, high = fb_high_ + operand.high, units = fb_units_ + operand.units;
      break;
    case AssignOp::subtract:
      low = fb_low_ - operand.high, high = fb_high_ - operand.low, units = fb_units_ + operand.units;
      break;
    case AssignOp::multiply:
    case AssignOp::divide: {  // divide only by a uniform value: operand holds its reciprocal's interval
      double products[4] = {fb_low_ * operand.low, fb_low_ * operand.high, fb_high_ * operand.low,
                            fb_high_ * operand.high};
      low = *std::min_element(products, products + 4), high = *std::max_element(products, products + 4);
      // δ(ab) ≤ |b|·δa + |a|·δb
      units = largest(operand.low, operand.high) * fb_units_ + largest(fb_low_, fb_high_) * operand.units;
      break;
    }
    case AssignOp::assign: MPSHADE_UNREACHABLE("combine() with '='");
  }
  if (!mask.empty()) low = std::min(low, fb_low_), high = std::max(high, fb_high_), units = std::max(units, fb_units_);
  set_framebuffer(units, low, high);
}

void TrackedShader::fb_function(const std::string& name, const Operand& operand) {
  MPSHADE_ASSERT(!operand.drawn, "isl composites FB with FB, a variable or a uniform value only");
  if (emitting_) builder_.assign(builder_.fb(), embedded::call(name, {operand.value}));
  note_operand(operand);
  fb_varies_ = fb_varies_ || operand.varies;
  // blend, over and under mix FB's channels through the alpha channel: each result channel reads all of FB.
  Dependencies read = all_channels();
  read.insert(operand.dependencies.begin(), operand.dependencies.end());
  depend("", read, statement_id(name + "(FB, x)"), true);
  // blend FB·(1−v)+v, over v·(1−FB.a)+FB·FB.a, under FB·(1−v.a)+v·v.a: convex mixes of [0,1] values,
  // so the interval is the hull. Gains: ∂blend/∂FB = 1 − v ≤ 1 − low(v), ∂blend/∂v = 1 − FB ≤ 1 − low(FB);
  // over and under as in the header comment, except that their mixing weight is bounded the same way.
  double fb_gain = 1, operand_gain = 1;
  if (name == "blend") fb_gain = 1 - operand.low, operand_gain = 1 - fb_low_;
  if (name == "over") fb_gain = 2, operand_gain = 1 - fb_low_;
  if (name == "under") fb_gain = 1 - operand.low, operand_gain = 2;
  set_framebuffer(fb_gain * fb_units_ + operand_gain * operand.units, std::min(fb_low_, operand.low),
                  std::max(fb_high_, operand.high));
}

void TrackedShader::transform(const Expression& matrix, const std::array<double, 16>& rows) {
  if (emitting_) builder_.assign(builder_.fb(), embedded::call("transform", {matrix}));
  depend("", all_channels(), statement_id("transform"), true);
  // Output channel j is Σᵢ FBᵢ·m[i][j] with every FBᵢ in [fb_low, fb_high].
  double gain = 0, low = 0, high = 0;
  for (int j = 0; j < 4; ++j) {
    double column_gain = 0, column_low = 0, column_high = 0;
    for (int i = 0; i < 4; ++i) {
      double m = rows[static_cast<size_t>(i) * 4 + static_cast<size_t>(j)];
      column_gain += std::fabs(m);
      column_low += std::min(m * fb_low_, m * fb_high_);
      column_high += std::max(m * fb_low_, m * fb_high_);
    }
    gain = std::max(gain, column_gain);
    low = j == 0 ? column_low : std::min(low, column_low);
    high = j == 0 ? column_high : std::max(high, column_high);
  }
  set_framebuffer(gain * fb_units_, low, high);
}

void TrackedShader::lookup(const Expression& table, double slope, double magnitude_after) {
  if (emitting_) builder_.assign(builder_.fb(), embedded::call("lookup", {table}));
  depend("", {}, statement_id("lookup"), false);
  // The table's entries are stored at the framebuffer's precision too: one more unit.
  set_framebuffer(slope * fb_units_ + 1, 0, magnitude_after);
}

Operand TrackedShader::save(const std::string& name) {
  if (emitting_) builder_.declare(DataClass::varying, BaseType::color, name, builder_.fb());
  ++statements_;
  Dependencies dependencies = all_channels();
  dependencies.insert(statement_id("varying v = FB"));
  return Operand{
      embedded::variable(name), fb_low_, fb_high_, fb_units_ + stores_per_statement, false, fb_varies_, dependencies};
}

TrackedShader::OpenBranch TrackedShader::open_branch() const {
  OpenBranch branch;
  branch.units_before = fb_units_, branch.low_before = fb_low_, branch.high_before = fb_high_;
  return branch;
}

void TrackedShader::begin_if(const Expression& condition) {
  if (emitting_) builder_.begin_if(condition);
  branches_.push_back(open_branch());
  branches_.back().varies_before = fb_varies_;
  branches_.back().condition_varies = fb_varies_;  // the categories' varying conditions test FB's channels
  branches_.back().dependencies_before = fb_dependencies_;
  branches_.back().condition = all_channels();
}

void TrackedShader::begin_else() {
  if (emitting_) builder_.begin_else();
  OpenBranch& branch = branches_.back();
  branch.then_units = fb_units_, branch.then_low = fb_low_, branch.then_high = fb_high_;
  branch.then_varies = fb_varies_;
  branch.then_dependencies = fb_dependencies_;
  fb_dependencies_ = branch.dependencies_before;
  branch.in_else = true;
  fb_units_ = branch.units_before, fb_low_ = branch.low_before, fb_high_ = branch.high_before;
  fb_varies_ = branch.varies_before;
}

void TrackedShader::end_if() {
  if (emitting_) builder_.end_if();
  OpenBranch branch = branches_.back();
  branches_.pop_back();
  // Without an else, the other path is the state before the if.
  double other_units = branch.in_else ? branch.then_units : branch.units_before;
  double other_low = branch.in_else ? branch.then_low : branch.low_before;
  double other_high = branch.in_else ? branch.then_high : branch.high_before;
  fb_units_ = std::max(fb_units_, other_units);
  fb_low_ = std::min(fb_low_, other_low), fb_high_ = std::max(fb_high_, other_high);
  fb_varies_ = fb_varies_ || (branch.in_else ? branch.then_varies : branch.varies_before) || branch.condition_varies;
  const auto& other = branch.in_else ? branch.then_dependencies : branch.dependencies_before;
  for (size_t c = 0; c < 4; ++c) {
    fb_dependencies_[c].insert(other[c].begin(), other[c].end());
    fb_dependencies_[c].insert(branch.condition.begin(), branch.condition.end());
  }
}

void TrackedShader::begin_while(const Expression& condition, int max_iterations, double high, double low) {
  if (emitting_) builder_.begin_while(condition);
  branches_.push_back(open_branch());
  branches_.back().while_iterations = max_iterations;
  branches_.back().while_high = high;
  branches_.back().while_low = low;
  branches_.back().varies_before = branches_.back().condition_varies = fb_varies_;
  branches_.back().dependencies_before = fb_dependencies_;
  branches_.back().condition = all_channels();
}

void TrackedShader::end_while() {
  if (emitting_) builder_.end_while();
  OpenBranch loop = branches_.back();
  branches_.pop_back();
  MPSHADE_ASSERT(loop.while_iterations > 0, "end_while without begin_while");
  // The body's growth, once per iteration the generator proved the loop can take at the most.
  double growth = fb_units_ - loop.units_before;
  fb_units_ = loop.units_before + growth * loop.while_iterations;
  fb_low_ = std::min(fb_low_, loop.low_before), fb_high_ = std::max(fb_high_, loop.high_before);
  fb_varies_ = fb_varies_ || loop.varies_before;
  // Zero iterations keep FB; the loop's condition decides how many run.
  for (size_t c = 0; c < 4; ++c) {
    fb_dependencies_[c].insert(loop.dependencies_before[c].begin(), loop.dependencies_before[c].end());
    fb_dependencies_[c].insert(loop.condition.begin(), loop.condition.end());
  }
}

void TrackedShader::repeat(int count, const std::function<void()>& body) {
  if (emitting_) builder_.begin_repeat(Expression(count));
  bool was_emitting = emitting_;
  const int body_start = emitting_ ? static_cast<int>(constructs_.size()) : replay_cursor_;
  for (int i = 0; i < std::max(count, 1); ++i) {
    if (i > 0) replay_cursor_ = body_start;  // the replays are the body's own statements again
    // A count of 0 still writes the body once; its budget is then thrown away.
    double units = fb_units_, low = fb_low_, high = fb_high_;
    body();
    emitting_ = false;
    if (count == 0) fb_units_ = units, fb_low_ = low, fb_high_ = high;
  }
  emitting_ = was_emitting;
  if (emitting_) builder_.end_repeat();
}

ErrorBudget TrackedShader::budget() const {
  return ErrorBudget{std::max(fb_units_, 1.0), std::max(magnitude_, 1.0), leaves_unit_range_, clamped_before_result_,
                     clamped_before_result_ ? 0 : operand_clamp_loss_};
}

std::string TrackedShader::vary_if_constant() {
  // An isl+ value outside [0,1] read by one more statement would be clamped by rgba8 first (see ErrorBudget).
  // So would a value computed from an operand rgba8 may have clamped (ErrorBudget::operand_clamp_loss).
  if (fb_varies_ || fb_low_ < 0 || fb_high_ > 1 || operand_clamp_loss_ > 0) return "";
  if (fb_low_ == 0 && fb_high_ == 0) {
    combine(AssignOp::add, drawn(embedded::texture("ramp")));
    return "; then FB += texture(\"ramp\"), so that the image varies";
  }
  // FB's interval need not be exact (isl's clamp of a folded value can make it 0 or 1 where the interval says
  // [0,1]), so the mix must vary for every constant c in [0,1]: c/2 + s/2 has slope 1/2 in s whatever c is, and
  // stays in [0,1] in the colour channels (the ramp's A of 1 makes A = c.a/2 + 1: isl clamps it to 1).
  combine(AssignOp::multiply, leaf(Expression(0.5), 0.5, 0.5));
  combine(AssignOp::add, drawn(embedded::texture("ramp", embedded::call("scale", {0.5, 1, 1}))));
  return "; then FB *= 0.5 and FB += texture(\"ramp\", scale(0.5, 1, 1)) (s/2), so that the image varies";
}

// -------------------------------------------------------------------------------------------- Cases

namespace {
bool within_unit_range(const image::Image& image) {
  const float* value = image.channel_data();
  for (size_t i = 0; i < image.pixel_count() * 4; ++i)
    if (!(value[i] >= 0 && value[i] <= 1)) return false;  // NaN too
  return true;
}
}  // namespace

Case make_case(std::string slug, std::string purpose, TrackedShader& shader, bool isl_plus, std::string geometry,
               std::string size) {
  purpose += shader.vary_if_constant();
  // An isl+ result at or below 0 everywhere is stored by rgba8 as the background itself, which no bound can tell
  // from an executor that draws nothing: a constant alpha makes the rgba8 image differ from it (the colour
  // channels are untouched, so what they show at fp16 and fp32 is unchanged).
  if (isl_plus && shader.fb_high() <= 0) {
    shader.assign(leaf(Expression(0.5), 0.5, 0.5), "a");
    purpose +=
        "; then FB.a = 0.5, so that rgba8 (which stores the negative values as 0) draws more than the "
        "background";
  }
  Case test;
  if (!shader.varies())
    test.file.constant =
        "an isl+ constant outside [0,1] (in the result or an operand): the test is how each format stores and "
        "combines it (rgba8 clamps it)";
  test.slug = std::move(slug);
  test.file.purpose = std::move(purpose);
  test.file.dialect = isl_plus ? "isl+" : "isl";
  // texture("bricks") on a 16×16 quad is one colour: its samples fall at texel 16i + 7.5 of 256, always inside a
  // brick (mortar is texels 0 and 1 of each 32-wide brick and 16-high course). At 20×20 they fall at 12.8i + 5.9,
  // which reaches the mortar's edge (texel 31.5 at i = 2, a row at 15.5), and so do those of scale(0.5) (6.4i + 2.7:
  // row 15.5) and scale(2) (25.6i + 12.3: texel 31.5); texture("grid") likewise (16×16: texel 4i + 1.5 of 64, never
  // on a line at 8k; 20×20: 3.2i + 1.1, 7.5 at i = 2). Tests with a varying if keep 16×16: their thresholds k/16
  // sit between the 16×16 ramp's pixel centres.
  const bool reads_bricks_or_grid =
      shader.source().find("\"bricks\"") != std::string::npos || shader.source().find("\"grid\"") != std::string::npos;
  if (geometry == "quad" && size == "16x16" && reads_bricks_or_grid &&
      shader.source().find("if (") == std::string::npos)
    size = "20x20";
  test.file.geometry = std::move(geometry);
  test.file.size = std::move(size);
  test.file.surfaces.push_back(testfile::ShaderSection{shader.source(), 0, std::nullopt});
  const ErrorBudget budget = shader.budget();
  test.file.expectations = argued_expectations(budget);
  if (budget.leaves_unit_range && !budget.clamped_before_result && budget.operand_clamp_loss == 0) {
    ErrorBudget inside = budget;
    inside.leaves_unit_range = false;
    test.rgba8_if_inside = argued_expectations(inside)[static_cast<size_t>(Precision::rgba8)];
  }
  return test;
}

void Category::add(Case test) {
  MPSHADE_ASSERT(!test.file.purpose.empty(), "every generated test says why it exists");
  // The interval said an isl+ result may leave [0,1] (and nothing before it did); if the rendered reference (of
  // the finished test: its lights and parameters are set by now) stays inside it, rgba8's clamp changes
  // nothing and its ordinary bound holds: no divergence to declare.
  if (test.rgba8_if_inside && within_unit_range(force_check().reference(test)))
    test.file.expectations[static_cast<size_t>(Precision::rgba8)] = *test.rgba8_if_inside;
  test.rgba8_if_inside.reset();
  // A divergence's bound that is not below the image's signal (the lint's bound-above-signal: an operand clamp
  // loss near the whole range, on an image that spans less) asserts nothing: it is dropped, and oracle (b) is the
  // divergence's numeric check (the corpus lint verifies that it fails an executor that draws nothing).
  testfile::Expectation& rgba8 = *test.file.expectations[static_cast<size_t>(Precision::rgba8)];
  if (rgba8.divergence && !rgba8.bounds.empty()) {
    for (const conformance::lint::Finding& finding : force_check().findings(test))
      if (finding.rule == "bound-above-signal" && finding.precision == Precision::rgba8) rgba8.bounds.clear();
  }
  // Every tenth case, counted from the first: fixed by the order the category adds them in.
  test.file.quick = cases_.size() % 10 == 0;
  cases_.push_back(std::move(test));
}

void Category::write(const std::string& root) const {
  namespace fs = std::filesystem;
  fs::path folder = fs::path(root) / name_;
  fs::create_directories(folder);
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (testfile::is_test_file_path(entry.path().string())) fs::remove(entry.path());
  }
  for (size_t i = 0; i < cases_.size(); ++i) {
    char number[24];
    std::snprintf(number, sizeof number, "%04zu", i);
    fs::path path = folder / (std::string(number) + "_" + cases_[i].slug + ".shader_test");
    std::ofstream out(path, std::ios::binary);
    out << testfile::format_test_file(cases_[i].file);
    MPSHADE_ASSERT(out.good(), "cannot write " + path.string());
  }
}

// -------------------------------------------------------------------------------------- Spec math

double spec_math(const std::string& name, const std::vector<double>& a) {
  auto x = [&](size_t i) { return a.at(i); };
  if (name == "abs") return std::fabs(x(0));
  if (name == "acos") return std::acos(x(0));
  if (name == "asin") return std::asin(x(0));
  if (name == "atan") return a.size() == 2 ? std::atan2(x(0), x(1)) : std::atan(x(0));
  if (name == "ceil") return std::ceil(x(0));
  if (name == "clamp") return std::fmin(std::fmax(x(0), x(1)), x(2));
  if (name == "cos") return std::cos(x(0));
  if (name == "exp") return std::exp(x(0));
  if (name == "floor") return std::floor(x(0));
  if (name == "log") return std::log(x(0));
  if (name == "max") return std::fmax(x(0), x(1));
  if (name == "min") return std::fmin(x(0), x(1));
  if (name == "mod") return x(0) - x(1) * std::floor(x(0) / x(1));
  if (name == "pow") return std::pow(x(0), x(1));
  if (name == "round") return std::round(x(0));
  if (name == "sign") return x(0) > 0 ? 1 : x(0) < 0 ? -1 : 0;
  if (name == "sin") return std::sin(x(0));
  if (name == "smoothstep") {
    if (x(2) < x(0)) return 0;
    if (x(2) >= x(1)) return 1;
    double t = (x(2) - x(0)) / (x(1) - x(0));
    return t * t * (3 - 2 * t);
  }
  if (name == "sqrt") return std::sqrt(x(0));
  if (name == "step") return x(1) < x(0) ? 0 : 1;
  if (name == "tan") return std::tan(x(0));
  MPSHADE_UNREACHABLE("spec_math: not a math built-in: " + name);
}

// ------------------------------------------------------------------------------------------ Spelling

Expression constant_colour(double r, double g, double b, double a) { return embedded::color(r, g, b, a); }

Expression fb_channel(int channel) { return embedded::variable("FB")[Expression(channel)]; }

std::string joined(std::initializer_list<std::string_view> parts) {
  size_t size = 0;
  for (std::string_view part : parts) size += part.size();
  std::string text;
  text.reserve(size);
  for (std::string_view part : parts) text += part;
  return text;
}

std::string number_slug(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  std::string slug;
  for (char c : std::string(text)) {
    if (c == '.') {
      slug += 'p';
    } else if (c == '-') {
      slug += 'm';
    } else if (c == '+') {
      continue;
    } else {
      slug += c;
    }
  }
  return slug;
}

}  // namespace mpshade::corpus
