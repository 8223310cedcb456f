// The lowering's varying values: the IR trees of varying expressions, with isl+ math legalised into what the IR
// computes (lowering.h).
#include "core/ir/lowering.h"

namespace mpshade::ir::lowering {

NodeId Lowerer::varying_builtin(const Call& call) {
  const lang::BuiltinSignature& signature = *call.builtin;
  const auto& args = call.arguments;
  auto not_lowered = [&](const std::string& what, const std::string& note = "") -> NodeId {
    fail(call.range, what + " is not lowered by mpshade yet" + note);
  };
  switch (signature.function) {
    case BuiltinFunction::texture:
      if (args.size() == 2 && args[1]->type.is_varying())
        return builder_.dependent_read(varying(*args[1]), string_argument(*args[0]));
      if (args.size() == 3) return not_lowered("texture() with a texgen mode");
      return builder_.texture(string_argument(*args[0]),
                              args.size() == 2 ? matrix_argument(*args[1]) : scene::Matrix4::identity());
    case BuiltinFunction::project:
      return builder_.project(string_argument(*args[0]),
                              args.size() == 2 ? matrix_argument(*args[1]) : scene::Matrix4::identity());
    case BuiltinFunction::environment:
      if (args.size() == 2) return not_lowered("environment() with a coordinate matrix");
      return builder_.environment(string_argument(*args[0]));
    case BuiltinFunction::ambient:
      return lighting(call.range, pass::LightingTerm::ambient, 0,
                      args.empty() ? std::optional<int>() : light_number(*args[0]));
    case BuiltinFunction::diffuse:
      return lighting(call.range, pass::LightingTerm::diffuse, 0,
                      args.empty() ? std::optional<int>() : light_number(*args[0]));
    case BuiltinFunction::specular: {
      const Expr& exponent = *args[args.size() == 1 ? 0 : 1];
      double e = fixed(evaluate(exponent), exponent.range, "parameter specular exponent").current.scalar();
      return lighting(call.range, pass::LightingTerm::specular, e,
                      args.size() == 1 ? std::optional<int>() : light_number(*args[0]));
    }
    case BuiltinFunction::transform: {
      NodeId fb = builder_.framebuffer();
      return builder_.transform(fb, matrix_argument(*args[0]));
    }
    case BuiltinFunction::lookup: {
      int table = lookup_table(*args[0]);
      return builder_.lookup(builder_.framebuffer(), table);
    }
    case BuiltinFunction::blend:
    case BuiltinFunction::over:
    case BuiltinFunction::under: {
      NodeId fb = builder_.framebuffer();
      NodeId v = varying(*args[0]);
      if (signature.function == BuiltinFunction::blend) return builder_.blend(fb, v);
      if (signature.function == BuiltinFunction::over) return builder_.over(fb, v);
      return builder_.under(fb, v);
    }
    case BuiltinFunction::min:
    case BuiltinFunction::max: {
      if (args.size() != 2) return not_lowered(std::string(signature.name) + "() of more than two values");
      NodeId a = varying(*args[0]);
      NodeId b = varying(*args[1]);
      return signature.function == BuiltinFunction::min ? builder_.minimum(a, b) : builder_.maximum(a, b);
    }
    case BuiltinFunction::runDiffuse:
      require_configured_light_vector(call, *args[0]);
      return lighting(call.range, pass::LightingTerm::diffuse, 0, configured_light_);
    case BuiltinFunction::runSpecular: {
      require_configured_light_vector(call, *args[1]);
      double e = fixed(evaluate(*args[0]), args[0]->range, "parameter specular exponent").current.scalar();
      return lighting(call.range, pass::LightingTerm::specular, e, configured_light_);
    }
    case BuiltinFunction::setupLight:
      return not_lowered("the value of setupLight() (its light's colour)",
                         ": call setupLight(n) as a statement and light with runDiffuse(lightVector) or "
                         "runSpecular(e, lightVector), or use diffuse(n) and specular(n, e)");
    default: return varying_math(call);
  }
}

NodeId Lowerer::varying_math(const Call& call) {
  const lang::BuiltinSignature& signature = *call.builtin;
  const auto& args = call.arguments;
  const std::string name = signature.name;
  switch (signature.function) {
    case BuiltinFunction::abs: {  // max(x, −x): two blends, exact
      NodeId negated = builder_.subtract(builder_.constant({0, 0, 0, 0}), varying(*args[0]));
      return builder_.maximum(varying(*args[0]), negated);
    }
    case BuiltinFunction::clamp:  // min(max(x, a), b), exact
      return builder_.minimum(builder_.maximum(varying(*args[0]), varying(*args[1])), varying(*args[2]));
    case BuiltinFunction::mix: {  // a·(1 − t) + b·t, exact
      NodeId one_minus_t = builder_.subtract(builder_.constant({1, 1, 1, 1}), varying(*args[2]));
      NodeId first = builder_.multiply(varying(*args[0]), one_minus_t);
      return builder_.add(first, builder_.multiply(varying(*args[1]), varying(*args[2])));
    }
    case BuiltinFunction::floor:
    case BuiltinFunction::ceil:
    case BuiltinFunction::round:
    case BuiltinFunction::sign:
    case BuiltinFunction::step:
    case BuiltinFunction::mod:
      fail(call.range, name +
                           "() of a varying value is not lowered by mpshade: it jumps, and a lookup table interpolates "
                           "linearly across a jump (an error up to the jump's height). Compare instead: "
                           "if (FB[0] > k) selects per pixel exactly");
    case BuiltinFunction::sqrt:
    case BuiltinFunction::exp:
    case BuiltinFunction::log:
    case BuiltinFunction::sin:
    case BuiltinFunction::cos:
    case BuiltinFunction::tan:
    case BuiltinFunction::asin:
    case BuiltinFunction::acos:
    case BuiltinFunction::atan:
    case BuiltinFunction::pow:
    case BuiltinFunction::smoothstep: break;  // per channel and smooth: a table
    case BuiltinFunction::dot: return dot_product(varying(*args[0]), varying(*args[1]), false);
    case BuiltinFunction::length: return length_of(*args[0], false);
    case BuiltinFunction::normalize: return normalized(*args[0]);
    default:
      // noise mixes the channels through its lattice: neither a per-channel table nor a colour matrix has it.
      fail(call.range, name +
                           "() of a varying value is not lowered by mpshade yet: it combines channels in a way "
                           "neither a lookup table (one channel at a time) nor a colour matrix computes; mpshade "
                           "lowers dot, length and normalize of varying colours");
  }
  // One argument varies per pixel; the others are fixed into the table.
  std::vector<std::size_t> per_pixel;
  for (std::size_t i = 0; i < args.size(); ++i)
    if (depends_on_pixel(*args[i])) per_pixel.push_back(i);
  if (per_pixel.size() != 1)
    fail(call.range, name + "() is computed by mpshade through a lookup table of one varying argument; here " +
                         std::to_string(per_pixel.size()) + " arguments vary per pixel");
  const std::size_t varying_argument = per_pixel.front();
  std::vector<Value> fixed_arguments;
  std::string text = name + "(";
  for (std::size_t i = 0; i < args.size(); ++i) {
    Value value = Value::of_color(0, 0, 0, 0);
    if (i != varying_argument) {
      value = lang::convert_value(
          fixed(evaluate(*args[i]), args[i]->range, "parameter argument of a math table").current, BaseType::color);
    }
    fixed_arguments.push_back(value);
    text += (i ? ", " : "") + (i == varying_argument ? std::string("x") : colour_text(value));
  }
  text += ")";
  const lang::BuiltinSignature* table_signature = &signature;
  // A varying float is a colour whose four channels hold it: the float built-in computes channel 0 only.
  const bool on_floats = signature.result_base != BaseType::color;
  ChannelFunction f{text, [table_signature, fixed_arguments, varying_argument, on_floats](int channel, double x) {
                      std::vector<Value> arguments = fixed_arguments;
                      arguments[varying_argument] = Value::of_color(x, x, x, x);
                      std::optional<Value> result = lang::evaluate_builtin(*table_signature, arguments);
                      MPSHADE_ASSERT(result.has_value(), "a math built-in without a value");
                      return result->numbers[on_floats ? 0 : static_cast<std::size_t>(channel)];
                    }};
  return builder_.function(varying(*args[varying_argument]), std::move(f));
}

NodeId Lowerer::dot_product(NodeId a, NodeId b, bool alpha_one) {
  scene::Matrix4 sum{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) sum[i][j] = (alpha_one && j == 3) ? 0 : 1;
  sum[3] = {0, 0, 0, 0};
  return builder_.transform(builder_.multiply(a, b), sum, {0, 0, 0, alpha_one ? 1.0 : 0.0});
}

NodeId Lowerer::length_of(const Expr& v, bool alpha_one, double at_least) {
  NodeId squares = dot_product(varying(v), varying(v), alpha_one);
  if (at_least > 0) squares = builder_.maximum(squares, builder_.constant({at_least, at_least, at_least, 1}));
  const lang::BuiltinSignature* sqrt_signature = nullptr;
  for (const lang::BuiltinSignature* overload : lang::builtin_overloads("sqrt", lang::Dialect::isl_plus))
    if (overload->result_base == BaseType::float_) sqrt_signature = overload;
  MPSHADE_ASSERT(sqrt_signature != nullptr, "the built-in table has sqrt(float)");
  ChannelFunction f{"sqrt(x)", [sqrt_signature](int, double x) {
                      const Value argument = Value::of_float(x);
                      std::optional<Value> result = lang::evaluate_builtin(*sqrt_signature, {&argument, 1});
                      MPSHADE_ASSERT(result.has_value(), "sqrt without a value");
                      return result->numbers[0];
                    }};
  return builder_.function(squares, std::move(f));
}

NodeId Lowerer::normalized(const Expr& v) {
  NodeId length = length_of(v, true, shortest_normalized_length * shortest_normalized_length);
  return builder_.divide(varying(v), length);
}

NodeId Lowerer::channel_of(NodeId colour, int k) {
  scene::Matrix4 replicate{};
  for (int j = 0; j < 4; ++j) replicate[k][j] = 1;
  return builder_.transform(colour, replicate);
}

bool Lowerer::depends_on_pixel(const Expr& expr) {
  switch (expr.kind) {
    case NodeKind::VariableRef: return expr.type.is_varying();
    case NodeKind::Unary: return depends_on_pixel(*static_cast<const Unary&>(expr).operand);
    case NodeKind::Binary: {
      const auto& binary = static_cast<const Binary&>(expr);
      return depends_on_pixel(*binary.left) || depends_on_pixel(*binary.right);
    }
    case NodeKind::Index: {
      const auto& index = static_cast<const Index&>(expr);
      return depends_on_pixel(*index.base) || depends_on_pixel(*index.index);
    }
    case NodeKind::Call: {
      const auto& call = static_cast<const Call&>(expr);
      if (call.function) return call.function->result.is_varying();
      if (!call.builtin || call.builtin->result_class == lang::ResultClass::varying) return true;
      return std::any_of(call.arguments.begin(), call.arguments.end(),
                         [](const ExprPtr& argument) { return depends_on_pixel(*argument); });
    }
    case NodeKind::Aggregate: {
      const auto& list = static_cast<const Aggregate&>(expr);
      return std::any_of(list.elements.begin(), list.elements.end(),
                         [](const ExprPtr& element) { return depends_on_pixel(*element); });
    }
    case NodeKind::Convert: return depends_on_pixel(*static_cast<const Convert&>(expr).operand);
    default: return false;
  }
}

NodeId Lowerer::varying(const Expr& expr) {
  if (!depends_on_pixel(expr)) {
    if (expr.type.base != BaseType::color && expr.type.base != BaseType::float_)
      fail(expr.range, "mpshade draws only colour values");
    // Convert nodes inside apply isl's clamp; saying it again at the top names the hidden slot (idempotent).
    bool clamps = expr.kind == NodeKind::Convert && static_cast<const Convert&>(expr).clamps;
    return constant_colour(evaluate(expr), clamps, expr.range);
  }
  switch (expr.kind) {
    case NodeKind::VariableRef: {
      const auto& ref = static_cast<const VariableRef&>(expr);
      if (ref.name == "FB" && ref.symbol && ref.symbol->kind == lang::ast::Symbol::Kind::predefined)
        return builder_.framebuffer();
      Binding* binding = ref.symbol ? slot(ref.symbol) : nullptr;
      if (!binding || binding->varying_name.empty() || !saved_.count(binding->varying_name))
        fail(ref.range, "varying variable '" + ref.name + "' is read before it is assigned");
      return builder_.variable(binding->varying_name);
    }
    case NodeKind::Convert: {
      const auto& convert = static_cast<const Convert&>(expr);
      if (convert.operand->type.is_varying()) {
        // A varying float is already a colour with the value in every channel, which is what converting a
        // float to a colour means (lang::convert_value), so a float → colour conversion is the value itself.
        bool float_or_colour = convert.operand->type.base == BaseType::color ||
                               (convert.operand->type.base == BaseType::float_ && convert.type.base == BaseType::color);
        if (!float_or_colour || (convert.type.base != BaseType::color && convert.type.base != BaseType::float_))
          fail(expr.range, "mpshade converts varying values only between float and color");
        return varying(*convert.operand);
      }
      return constant_colour(evaluate(*convert.operand), convert.clamps, expr.range);
    }
    case NodeKind::Call: {
      const auto& call = static_cast<const Call&>(expr);
      if (call.function) fail(call.range, "mpshade lowers a varying function call only as FB = f(...)");
      return varying_builtin(call);
    }
    case NodeKind::Binary: {
      const auto& binary = static_cast<const Binary&>(expr);
      switch (binary.op) {
        case BinaryOp::add: return builder_.add(varying(*binary.left), varying(*binary.right));
        case BinaryOp::subtract: return builder_.subtract(varying(*binary.left), varying(*binary.right));
        case BinaryOp::multiply: return builder_.multiply(varying(*binary.left), varying(*binary.right));
        case BinaryOp::divide: {
          NodeId left = varying(*binary.left);
          if (depends_on_pixel(*binary.right)) return builder_.divide(left, varying(*binary.right));
          return builder_.multiply(left, reciprocal(*binary.right));
        }
        default: fail(expr.range, "a relation is not a value");
      }
    }
    case NodeKind::Unary: {
      const auto& unary = static_cast<const Unary&>(expr);
      NodeId zero = builder_.constant({0, 0, 0, 0});
      return builder_.subtract(zero, varying(*unary.operand));
    }
    case NodeKind::Index: {  // c[k]: channel k of a varying colour, as a varying float
      const auto& index = static_cast<const Index&>(expr);
      return channel_of(varying(*index.base), uniform_channel(*index.index));
    }
    default: fail(expr.range, std::string("mpshade does not lower a varying ") + node_kind_name(expr.kind) + " yet");
  }
}

NodeId Lowerer::reciprocal(const Expr& divisor) {
  const Expr* inner = &divisor;
  if (inner->kind == NodeKind::Convert && !static_cast<const Convert*>(inner)->operand->type.is_varying())
    inner = static_cast<const Convert*>(inner)->operand.get();
  MPSHADE_ASSERT(!depends_on_pixel(*inner), "a per-pixel divisor is lowered as a Divide node");
  Operand one_over = lift({evaluate(*inner)}, [](const std::vector<Value>& v) {
    Value c = lang::convert_value(v[0], BaseType::color);
    for (std::size_t i = 0; i < 4; ++i) c.numbers[i] = 1 / c.numbers[i];
    return c;
  });
  return constant_colour(one_over, false, divisor.range);
}

}  // namespace mpshade::ir::lowering
