// isl+ math through lookup tables (see math_tables.h).
#include "core/select/math_tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "core/ir/value_ranges.h"
#include "core/support/internal_error.h"

namespace mpshade::select {

namespace {

using ir::ChannelIntervals;
using ir::Interval;
using ir::Kind;
using ir::NodeId;

const char* const channel_names[4] = {"red", "green", "blue", "alpha"};

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", x);
  return text;
}

// "on [0, 1]" when every channel has one domain, else "on r[0, 2] g[0, 2] b[0, 2] a[1, 1]".
std::string domain_text(const ChannelIntervals& domain) {
  auto one = [](const Interval& i) { return "[" + number(i.low) + ", " + number(i.high) + "]"; };
  if (std::all_of(domain.begin(), domain.end(), [&](const Interval& i) { return i == domain[0]; }))
    return "on " + one(domain[0]);
  std::string text = "on";
  for (std::size_t c = 0; c < 4; ++c) text += std::string(" ") + "rgba"[c] + one(domain[c]);
  return text;
}

// A channel whose domain is one point needs no indexing: its table entries are all the same.
bool is_point(const Interval& i) { return i.low == i.high; }

class MathLowering {
 public:
  MathLowering(const ir::Shader& shader, const SelectionOptions& options)
      : shader_(shader),
        precision_(options.precision),
        lut_size_(options.lut_size > 0 ? options.lut_size : default_lut_size(options.precision)) {
    ir::RangeInputs inputs;
    inputs.stores_clamp_to_unit_range = options.precision == Precision::rgba8;
    inputs.function_samples = lut_size_;
    inputs.ambient_light_sum = options.ambient_light_sum;
    inputs.direct_light_sum = options.direct_light_sum;
    inputs.texture_ranges = options.texture_ranges;
    if (shader.clamp_to_unit_range) inputs.incoming_framebuffer = {Interval{0, 1}, {0, 1}, {0, 1}, {0, 1}};
    ranges_ = ir::analyse_value_ranges(shader, inputs);
  }

  ir::Shader run() {
    rewrite_block(shader_.body);
    return std::move(shader_);
  }

 private:
  void rewrite_block(const std::vector<ir::Statement>& block) {
    for (const ir::Statement& statement : block) {
      if (const auto* write = std::get_if<ir::FramebufferWrite>(&statement)) {
        statement_origin_ = write->origin;
        rewrite(write->tree);
      } else if (const auto* conditional = std::get_if<ir::Conditional>(&statement)) {
        rewrite_block(conditional->then_branch);
        rewrite_block(conditional->else_branch);
      } else if (const auto* loop = std::get_if<ir::Loop>(&statement)) {
        rewrite_block(loop->body);
      }
    }
  }

  ir::Node& at(NodeId id) { return shader_.expressions[id]; }

  // Children first, so a subtree copied for the Newton step is already free of Function and Divide nodes.
  void rewrite(NodeId id) {
    std::vector<NodeId> operands = at(id).operands;
    for (NodeId operand : operands) rewrite(operand);
    if (at(id).kind == Kind::Function) lower_function(id);
    if (at(id).kind == Kind::Divide) lower_divide(id);
  }

  pass::SourceOrigin origin_of(NodeId id) {
    const pass::SourceOrigin& origin = at(id).origin;
    return origin.line != 0 ? origin : statement_origin_;
  }

  const ChannelIntervals& domain_of(NodeId id) {
    auto found = ranges_.table_domain.find(id);
    MPSHADE_ASSERT(found != ranges_.table_domain.end(), "a Function or Divide node the range analysis did not reach");
    return found->second;
  }

  void require_bounded(NodeId id, const ChannelIntervals& domain, const std::string& what) {
    for (std::size_t c = 0; c < 4; ++c) {
      if (domain[c].bounded()) continue;
      throw SelectionError(
          origin_of(id),
          what + ": gl12 computes it from a lookup table over the argument's range, and that range is unbounded (" +
              channel_names[c] + " channel: " + ir::format_interval(domain[c]) +
              "; shader parameters, lighting without a known scene, an unknown incoming FB and loops that grow a "
              "value have no bound). Bound the argument first, e.g. with clamp(x, 0, 4) or min(x, 4)");
    }
  }

  // The table of f over `domain` (channel c over domain[c]) with `lut_size_` entries, built once per
  // distinct function, domain and size.
  int table(const ir::ChannelFunction& f, const ChannelIntervals& domain, NodeId id) {
    Key key{f.name, domain};
    for (const auto& [known, index] : built_)
      if (known.name == key.name && known.domain == key.domain) return index;
    pass::LookupTable lut;
    lut.function = f.name + " " + domain_text(domain);
    lut.size = lut_size_;
    for (int c = 0; c < 4; ++c) {
      const Interval& d = domain[static_cast<std::size_t>(c)];
      for (int i = 0; i < lut_size_; ++i) {
        double x = is_point(d) ? d.low : ir::table_sample_point(d, i, lut_size_);
        double y = f.at(c, x);
        if (!std::isfinite(y)) {
          throw SelectionError(origin_of(id), f.name + " is " + (std::isnan(y) ? "undefined" : "infinite") +
                                                  " at x = " + number(x) + ", inside the argument's range " +
                                                  ir::format_interval(d) + " (" + channel_names[c] +
                                                  " channel): a lookup table needs finite values over the whole "
                                                  "range. Keep the argument inside the function's domain, e.g. "
                                                  "with clamp() or max(x, 0.001)");
        }
        lut.entries[static_cast<std::size_t>(c)].push_back(y);
      }
    }
    shader_.lookup_tables.push_back(std::move(lut));
    int index = static_cast<int>(shader_.lookup_tables.size() - 1);
    built_.emplace_back(std::move(key), index);
    return index;
  }

  NodeId add_node(Kind kind, std::vector<NodeId> operands, NodeId like) {
    ir::Node node;
    node.kind = kind;
    node.operands = std::move(operands);
    return add(std::move(node), like);
  }

  NodeId add(ir::Node node, NodeId like) {
    node.origin = at(like).origin;
    return shader_.expressions.add(std::move(node));
  }

  // The constant colour of `id` if it is a Constant node.
  const pass::Colour* constant(NodeId id) { return at(id).kind == Kind::Constant ? &at(id).colour : nullptr; }

  // x = a·y + d per channel, with y a subtree of x and a, d constants: a Multiply, Add or Subtract with a
  // Constant, or a ScaleBias. nullopt when x is none of these.
  struct Affine {
    NodeId y;
    pass::Colour a, d;
  };
  std::optional<Affine> affine_of(NodeId x) {
    const ir::Node& n = at(x);
    const pass::Colour zero{0, 0, 0, 0}, one{1, 1, 1, 1};
    if (n.kind == Kind::ScaleBias) return Affine{n.operands[0], n.colour, n.bias};
    if (n.operands.size() != 2) return std::nullopt;
    NodeId left = n.operands[0], right = n.operands[1];
    if (n.kind == Kind::Multiply && constant(right)) return Affine{left, *constant(right), zero};
    if (n.kind == Kind::Multiply && constant(left)) return Affine{right, *constant(left), zero};
    if (n.kind == Kind::Add && constant(right)) return Affine{left, one, *constant(right)};
    if (n.kind == Kind::Add && constant(left)) return Affine{right, one, *constant(left)};
    if (n.kind == Kind::Subtract && constant(right)) {
      pass::Colour negated = *constant(right);
      for (double& v : negated) v = -v;
      return Affine{left, one, negated};
    }
    if (n.kind == Kind::Subtract && constant(left)) return Affine{right, {-1, -1, -1, -1}, *constant(left)};
    return std::nullopt;
  }

  // Range reduction onto the table's [0, 1], then Lookup: a new subtree reading `x`. The reduction is
  // index = S·x + B per channel; where x is itself an affine function of a subtree y (texture·2 − 1), the
  // two compose into one ScaleBias of y, often the identity, which costs no pass at all. Not at rgba8, whose
  // stores clamp each intermediate step (clamp(2t) − 1 is not 2t − 1).
  NodeId table_read(NodeId x, const ChannelIntervals& domain, int table_index, NodeId like) {
    pass::Colour scale, bias;
    for (std::size_t c = 0; c < 4; ++c) {
      const Interval& d = domain[c];
      scale[c] = is_point(d) ? 0 : 1 / (d.high - d.low);  // a point channel's entries are all the same
      bias[c] = is_point(d) ? 0 : -d.low / (d.high - d.low);
    }
    while (precision_ != Precision::rgba8) {
      std::optional<Affine> inner = affine_of(x);
      if (!inner) break;
      for (std::size_t c = 0; c < 4; ++c) {
        bias[c] += scale[c] * inner->d[c];
        scale[c] *= inner->a[c];
      }
      x = inner->y;
    }
    bool identity = true;
    for (std::size_t c = 0; c < 4; ++c) identity = identity && (is_point(domain[c]) || (scale[c] == 1 && bias[c] == 0));
    NodeId input = x;
    if (!identity) {
      ir::Node reduce;
      reduce.kind = Kind::ScaleBias;
      reduce.colour = scale;
      reduce.bias = bias;
      reduce.operands = {x};
      input = add(std::move(reduce), like);
    }
    ir::Node lookup;
    lookup.kind = Kind::Lookup;
    lookup.index = table_index;
    lookup.operands = {input};
    return add(std::move(lookup), like);
  }

  void lower_function(NodeId id) {
    const ChannelIntervals domain = domain_of(id);
    const ir::ChannelFunction f = at(id).function;
    require_bounded(id, domain, f.name + " of a varying value");
    int table_index = table(f, domain, id);
    NodeId read = table_read(at(id).operands[0], domain, table_index, id);
    at(id) = shader_.expressions[read];  // the Function node becomes the table read (the tree keeps its root)
  }

  NodeId copy_tree(NodeId root) {
    ir::Node copy = at(root);
    for (NodeId& operand : copy.operands) operand = copy_tree(operand);
    return shader_.expressions.add(std::move(copy));
  }

  void lower_divide(NodeId id) {
    const ChannelIntervals divisor = domain_of(id);
    require_bounded(id, divisor, "a division by a varying value");
    for (std::size_t c = 0; c < 4; ++c) {
      if (!divisor[c].contains(0)) continue;
      throw SelectionError(origin_of(id), "division by a value whose range " + ir::format_interval(divisor[c]) + " (" +
                                              channel_names[c] +
                                              " channel) contains 0: gl12 computes 1/b from a lookup table over b's "
                                              "range, which must exclude 0. Keep the divisor away from 0, e.g. "
                                              "max(b, 0.01)");
    }
    NodeId a = at(id).operands[0];
    NodeId b = at(id).operands[1];
    ir::Node product;
    product.kind = Kind::Multiply;
    if (precision_ == Precision::rgba8) {
      // rgba8 holds [0, 1] only, and 1/b ≥ 1 there: the table holds lo/b ≤ 1, the product a·lo/b is stored, and
      // a scale by 1/lo brings it back (clamped by the store, as the format implies).
      pass::Colour low;
      for (std::size_t c = 0; c < 4; ++c) low[c] = divisor[c].low;
      ir::ChannelFunction scaled{"lo/x", [low](int c, double x) { return low[static_cast<std::size_t>(c)] / x; }};
      NodeId r = table_read(b, divisor, table(scaled, divisor, id), id);
      product.operands = {a, r};
      NodeId scaled_product = add(std::move(product), id);
      ir::Node rescale;
      rescale.kind = Kind::ScaleBias;
      for (std::size_t c = 0; c < 4; ++c) rescale.colour[c] = 1 / low[c];
      rescale.bias = {0, 0, 0, 0};
      rescale.operands = {scaled_product};
      rescale.origin = at(id).origin;
      at(id) = std::move(rescale);
      return;
    }
    ir::ChannelFunction reciprocal{"1/x", [](int, double x) { return 1 / x; }};
    int table_index = table(reciprocal, divisor, id);
    NodeId b_again = copy_tree(b);
    NodeId r = table_read(b, divisor, table_index, id);
    NodeId r_again = table_read(copy_tree(b), divisor, table_index, id);
    // r · (2 − b · r)
    NodeId two = add_node(Kind::Constant, {}, id);
    at(two).colour = {2, 2, 2, 2};
    NodeId correction = add_node(Kind::Subtract, {two, add_node(Kind::Multiply, {b_again, r_again}, id)}, id);
    product.operands = {a, add_node(Kind::Multiply, {r, correction}, id)};
    product.origin = at(id).origin;
    at(id) = std::move(product);
  }

  struct Key {
    std::string name;
    ChannelIntervals domain;
  };

  ir::Shader shader_;
  Precision precision_;
  int lut_size_;
  ir::ValueRanges ranges_;
  std::vector<std::pair<Key, int>> built_;
  pass::SourceOrigin statement_origin_;
};

}  // namespace

ir::Shader lower_math_through_tables(const ir::Shader& shader, const SelectionOptions& options) {
  return MathLowering(shader, options).run();
}

}  // namespace mpshade::select
