// Value-range analysis of IR shaders (see value_ranges.h).
#include "core/ir/value_ranges.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/support/internal_error.h"

namespace mpshade::ir {

bool Interval::bounded() const { return std::isfinite(low) && std::isfinite(high); }

std::string format_interval(const Interval& interval) {
  char text[64];
  std::snprintf(text, sizeof text, "[%.6g, %.6g]", interval.low, interval.high);
  return text;
}

double table_sample_point(const Interval& domain, int i, int size) {
  MPSHADE_ASSERT(size >= 2, "a table needs two entries");
  if (i == size - 1) return domain.high;  // exactly, so the last entry is f(high) and not f(high − ulp)
  return domain.low + (domain.high - domain.low) * static_cast<double>(i) / static_cast<double>(size - 1);
}

namespace {

const Interval unit{0, 1};
const Interval everything{};

Interval exactly(double x) { return {x, x}; }

// inf − inf and friends: an undefined endpoint means the bound is lost on that side.
double or_else(double x, double fallback) { return std::isnan(x) ? fallback : x; }

Interval add(const Interval& a, const Interval& b) {
  return {or_else(a.low + b.low, -infinite), or_else(a.high + b.high, infinite)};
}
Interval subtract(const Interval& a, const Interval& b) {
  return {or_else(a.low - b.high, -infinite), or_else(a.high - b.low, infinite)};
}
// 0 · ±inf is taken as 0: an endpoint 0 means the factor is exactly 0 there, not a limit.
double times(double x, double y) { return x == 0 || y == 0 ? 0 : x * y; }
Interval multiply(const Interval& a, const Interval& b) {
  double p[4] = {times(a.low, b.low), times(a.low, b.high), times(a.high, b.low), times(a.high, b.high)};
  return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
// x² for x in a: from 0 when a straddles 0.
Interval square(const Interval& a) {
  double low = times(a.low, a.low), high = times(a.high, a.high);
  if (a.contains(0)) return {0, std::max(low, high)};
  return {std::min(low, high), std::max(low, high)};
}
Interval minimum(const Interval& a, const Interval& b) { return {std::min(a.low, b.low), std::min(a.high, b.high)}; }
Interval maximum(const Interval& a, const Interval& b) { return {std::max(a.low, b.low), std::max(a.high, b.high)}; }
Interval hull(const Interval& a, const Interval& b) { return {std::min(a.low, b.low), std::max(a.high, b.high)}; }
Interval clamp_to_unit(const Interval& a) { return {std::clamp(a.low, 0.0, 1.0), std::clamp(a.high, 0.0, 1.0)}; }
Interval reciprocal(const Interval& a) {
  if (a.contains(0)) return everything;
  return {1 / a.high, 1 / a.low};
}
Interval one_minus(const Interval& a) { return subtract(exactly(1), a); }

ChannelIntervals per_channel(const ChannelIntervals& a, const ChannelIntervals& b,
                             Interval (*op)(const Interval&, const Interval&)) {
  ChannelIntervals out;
  for (std::size_t c = 0; c < 4; ++c) out[c] = op(a[c], b[c]);
  return out;
}

ChannelIntervals all(const Interval& interval) { return {interval, interval, interval, interval}; }

// The hull of f at the table's sample points over `domain`; unbounded when a sample is not finite (the
// lowering refuses that table and says why).
Interval sampled_hull(const ChannelFunction& f, int channel, const Interval& domain, int samples) {
  if (!domain.bounded()) return everything;
  if (domain.low == domain.high) samples = 1;
  Interval result{infinite, -infinite};
  for (int i = 0; i < samples; ++i) {
    double x = samples == 1 ? domain.low : table_sample_point(domain, i, samples);
    double y = f.at(channel, x);
    if (!std::isfinite(y)) return everything;
    result = hull(result, exactly(y));
  }
  return result;
}

struct State {
  ChannelIntervals framebuffer;
  std::map<int, ChannelIntervals> variables;
  friend bool operator==(const State&, const State&) = default;
};

State join(const State& a, const State& b) {
  State out{per_channel(a.framebuffer, b.framebuffer, hull), a.variables};
  for (const auto& [variable, intervals] : b.variables) {
    auto found = out.variables.find(variable);
    out.variables[variable] = found == out.variables.end() ? intervals : per_channel(found->second, intervals, hull);
  }
  return out;
}

// Bounds of `next` that moved beyond `previous` become unbounded on that side.
ChannelIntervals widen(const ChannelIntervals& previous, const ChannelIntervals& next) {
  ChannelIntervals out = next;
  for (std::size_t c = 0; c < 4; ++c) {
    if (next[c].low < previous[c].low) out[c].low = -infinite;
    if (next[c].high > previous[c].high) out[c].high = infinite;
  }
  return out;
}

class Analysis {
 public:
  Analysis(const Shader& shader, const RangeInputs& inputs) : shader_(shader), inputs_(inputs) {
    ranges_.of_node.assign(shader.expressions.nodes.size(), all(everything));
  }

  ValueRanges run() {
    State state;
    state.framebuffer = inputs_.incoming_framebuffer;
    if (inputs_.stores_clamp_to_unit_range) state.framebuffer = stored(state.framebuffer);
    walk(shader_.body, state);
    return std::move(ranges_);
  }

 private:
  ChannelIntervals stored(const ChannelIntervals& value) const {
    if (!inputs_.stores_clamp_to_unit_range) return value;
    ChannelIntervals out;
    for (std::size_t c = 0; c < 4; ++c) out[c] = clamp_to_unit(value[c]);
    return out;
  }

  void walk(const std::vector<Statement>& block, State& state) {
    for (const Statement& statement : block) {
      if (const auto* write = std::get_if<FramebufferWrite>(&statement)) {
        state.framebuffer = stored(node(write->tree, state));
      } else if (const auto* save = std::get_if<SaveVariable>(&statement)) {
        state.variables[save->variable] = state.framebuffer;
      } else if (const auto* conditional = std::get_if<Conditional>(&statement)) {
        State then_state = state;
        walk(conditional->then_branch, then_state);
        State else_state = state;
        walk(conditional->else_branch, else_state);
        state = join(then_state, else_state);
      } else if (const auto* loop = std::get_if<Loop>(&statement)) {
        // The loop head sees the entry state or the state after any number of iterations.
        State head = state;
        for (int round = 0;; ++round) {
          State after = head;
          walk(loop->body, after);
          State next = join(head, after);
          if (next == head) break;
          if (round >= inputs_.loop_widening_after) {
            next.framebuffer = widen(head.framebuffer, next.framebuffer);
            for (auto& [variable, intervals] : next.variables) {
              auto before = head.variables.find(variable);
              if (before != head.variables.end()) intervals = widen(before->second, intervals);
            }
          }
          MPSHADE_ASSERT(round < inputs_.loop_widening_after + 64, "value ranges of a loop do not converge");
          head = std::move(next);
        }
        state = head;
      }
    }
  }

  ChannelIntervals node(NodeId id, const State& state) {
    ChannelIntervals value = compute(id, state);
    // Every operator's result is a stored value or (Multiply(Texture, Constant)) a clamped source colour.
    if (!shader_.expressions[id].operands.empty()) value = stored(value);
    ranges_.of_node[static_cast<std::size_t>(id)] = value;
    return value;
  }

  // A selection in its own colour (a light shader's) sums at most that colour per light; otherwise the
  // selected lights are some of the scene's and their sum is at most the scene's sum.
  static Colour light_bound(const pass::LightSelection& selection, const Colour& scene_sum) {
    if (!selection.colour || !selection.lights) return scene_sum;
    Colour bound{};
    for (std::size_t c = 0; c < 4; ++c)
      bound[c] = (*selection.colour)[c] * static_cast<double>(selection.lights->size());
    return bound;
  }

  ChannelIntervals lighting(const Colour& bound) const {
    ChannelIntervals out;
    for (std::size_t c = 0; c < 3; ++c) out[c] = {std::min(0.0, bound[c]), std::max(0.0, bound[c])};
    out[3] = exactly(1);
    return out;
  }

  ChannelIntervals texture_range(const std::string& name) const {
    auto found = inputs_.texture_ranges.find(name);
    return found != inputs_.texture_ranges.end() ? found->second : all(unit);
  }

  ChannelIntervals compute(NodeId id, const State& state) {
    const Node& n = shader_.expressions[id];
    std::vector<ChannelIntervals> operand;
    for (NodeId child : n.operands) operand.push_back(node(child, state));
    ChannelIntervals out;
    switch (n.kind) {
      case Kind::Framebuffer: return state.framebuffer;
      case Kind::Constant:
        for (std::size_t c = 0; c < 4; ++c) out[c] = exactly(n.colour[c]);
        return out;
      case Kind::Parameter: return all(everything);
      case Kind::Texture: {
        const ChannelIntervals texels = texture_range(n.texture);
        for (std::size_t c = 0; c < 4; ++c) out[c] = multiply(texels[c], exactly(n.colour[c]));
        return out;
      }
      case Kind::Project:
      case Kind::Environment:
      case Kind::DependentRead: return texture_range(n.texture);
      case Kind::Ambient: return lighting(light_bound(n.lights, inputs_.ambient_light_sum));
      case Kind::Diffuse:
      case Kind::Specular: return lighting(light_bound(n.lights, inputs_.direct_light_sum));
      case Kind::Variable: {
        auto found = state.variables.find(n.index);
        return found == state.variables.end() ? all(everything) : found->second;
      }
      case Kind::Add: return per_channel(operand[0], operand[1], add);
      case Kind::Subtract: return per_channel(operand[0], operand[1], subtract);
      case Kind::Multiply:
        // x · x of two copies of one tree (dot(v, v), length, normalize) is a square: never below 0.
        if (same_tree(n.operands[0], n.operands[1])) {
          for (std::size_t c = 0; c < 4; ++c) out[c] = square(operand[0][c]);
          return out;
        }
        return per_channel(operand[0], operand[1], multiply);
      case Kind::Minimum: return per_channel(operand[0], operand[1], minimum);
      case Kind::Maximum: return per_channel(operand[0], operand[1], maximum);
      case Kind::Blend:  // a·(1 − v) + v
        for (std::size_t c = 0; c < 4; ++c)
          out[c] = add(multiply(operand[0][c], one_minus(operand[1][c])), operand[1][c]);
        return out;
      case Kind::Over:  // v·(1 − a.alpha) + a·a.alpha
        for (std::size_t c = 0; c < 4; ++c)
          out[c] = add(multiply(operand[1][c], one_minus(operand[0][3])), multiply(operand[0][c], operand[0][3]));
        return out;
      case Kind::Under:  // a·(1 − v.alpha) + v·v.alpha
        for (std::size_t c = 0; c < 4; ++c)
          out[c] = add(multiply(operand[0][c], one_minus(operand[1][3])), multiply(operand[1][c], operand[1][3]));
        return out;
      case Kind::Masked:
        for (std::size_t c = 0; c < 4; ++c) out[c] = (n.mask & (1u << c)) ? operand[1][c] : operand[0][c];
        return out;
      case Kind::Lookup: {
        MPSHADE_ASSERT(n.index >= 0 && static_cast<std::size_t>(n.index) < shader_.lookup_tables.size(),
                       "lookup of an unknown table");
        const pass::LookupTable& table = shader_.lookup_tables[static_cast<std::size_t>(n.index)];
        for (std::size_t c = 0; c < 4; ++c) {
          const auto& entries = table.entries[c];
          out[c] = {*std::min_element(entries.begin(), entries.end()),
                    *std::max_element(entries.begin(), entries.end())};
        }
        return out;
      }
      case Kind::Transform:  // the pixel as a row vector: out_j = Σ_i a_i · M[i][j] + bias_j
        for (int j = 0; j < 4; ++j) {
          Interval sum = exactly(n.bias[static_cast<std::size_t>(j)]);
          for (int i = 0; i < 4; ++i)
            sum = add(sum, multiply(operand[0][static_cast<std::size_t>(i)], exactly(n.matrix[i][j])));
          out[static_cast<std::size_t>(j)] = sum;
        }
        return out;
      case Kind::ScaleBias:
        for (std::size_t c = 0; c < 4; ++c)
          out[c] = add(multiply(operand[0][c], exactly(n.colour[c])), exactly(n.bias[c]));
        return out;
      case Kind::Clamp:
        for (std::size_t c = 0; c < 4; ++c) out[c] = clamp_to_unit(operand[0][c]);
        return out;
      case Kind::Function: {
        ChannelIntervals domain = stored(operand[0]);
        ranges_.table_domain[id] = domain;
        for (std::size_t c = 0; c < 4; ++c)
          out[c] = sampled_hull(n.function, static_cast<int>(c), domain[c], inputs_.function_samples);
        return out;
      }
      case Kind::Divide: {
        ChannelIntervals divisor = stored(operand[1]);
        ranges_.table_domain[id] = divisor;
        for (std::size_t c = 0; c < 4; ++c) out[c] = multiply(operand[0][c], reciprocal(divisor[c]));
        return out;
      }
    }
    MPSHADE_UNREACHABLE("ir::Kind in the value-range analysis");
  }

  // Whether two trees compute the same value: the same kinds, payloads and operands (within one statement
  // a Framebuffer leaf is one value, and a Function is named by its function and fixed arguments).
  bool same_tree(NodeId a, NodeId b) const {
    const Node& x = shader_.expressions[a];
    const Node& y = shader_.expressions[b];
    if (x.kind != y.kind || x.colour != y.colour || x.bias != y.bias || !(x.matrix == y.matrix) ||
        x.texture != y.texture || x.exponent != y.exponent || x.index != y.index || x.mask != y.mask ||
        x.function.name != y.function.name || x.operands.size() != y.operands.size())
      return false;
    for (std::size_t i = 0; i < x.operands.size(); ++i)
      if (!same_tree(x.operands[i], y.operands[i])) return false;
    return true;
  }

  const Shader& shader_;
  const RangeInputs& inputs_;
  ValueRanges ranges_;
};

}  // namespace

ValueRanges analyse_value_ranges(const Shader& shader, const RangeInputs& inputs) {
  return Analysis(shader, inputs).run();
}

}  // namespace mpshade::ir
