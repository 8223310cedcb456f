// The lowering's statements: assignments, varying conditionals and loops, and the relations that decide them
// (lowering.h).
#include "core/ir/lowering.h"

namespace mpshade::ir::lowering {

LoweredShader Lowerer::run() {
  const FunctionDef* shader = program_.shader;
  if (!shader || !shader->body) fail(program_.ast->range, "the file defines no shader to compile");
  frames_.emplace_back();  // globals
  for (const auto& item : program_.ast->items) {
    if (item->kind == NodeKind::VarDecl) declare(static_cast<const VarDecl&>(*item));
  }
  frames_.emplace_back();
  for (const auto& parameter : shader->parameters) bind_shader_argument(*parameter);
  execute(*shader->body);
  frames_.pop_back();
  LoweredShader lowered;
  lowered.shader = builder_.finish();
  lowered.hidden_parameters = std::move(hidden_);
  lowered.parameters = parameters_;
  lowered.fixed_parameter_uses = std::move(fixed_uses_);
  lowered.statement_ranges = std::move(statement_ranges_);
  if (auto assigned = light_vector_assignments_.begin(); assigned != light_vector_assignments_.end())
    lowered.light_vector_assignment = *assigned;
  return lowered;
}

void Lowerer::declare(const VarDecl& declaration) {
  if (!declaration.symbol) return;
  Binding& binding = frames_.back()[declaration.symbol];
  binding = Binding{};
  binding.varying_depth = varying_depth_;
  if (declaration.symbol->type.is_varying()) {
    binding.varying_name = declaration.name + "#" + std::to_string(++varying_count_);
    if (declaration.initializer) {
      spend(declaration.range);
      assign_varying_variable(binding.varying_name, *declaration.initializer, declaration.range);
    }
    return;
  }
  if (declaration.initializer) binding.value = evaluate(*declaration.initializer);
}

void Lowerer::assign_varying_variable(const std::string& name, const Expr& value, const lang::SourceRange& range) {
  const Expr* inner = &value;
  while (inner->kind == NodeKind::Convert && static_cast<const Convert*>(inner)->operand->type.is_varying())
    inner = static_cast<const Convert*>(inner)->operand.get();
  bool is_fb = inner->kind == NodeKind::VariableRef && static_cast<const VariableRef*>(inner)->name == "FB";
  if (is_fb) {
    builder_.save_framebuffer(name, origin(range));
    saved_.insert(name);
    return;
  }
  compute_into_variable(
      name, [&] { return varying(value); }, range);
}

void Lowerer::compute_into_variable(const std::string& name, const std::function<NodeId()>& tree,
                                    const lang::SourceRange& range) {
  std::string keep = keep_framebuffer(range);
  builder_.assign_framebuffer(tree(), origin(range));
  builder_.save_framebuffer(name, origin(range));
  builder_.assign_framebuffer(builder_.variable(keep), origin(range));
  saved_.insert(name);
}

std::string Lowerer::keep_framebuffer(const lang::SourceRange& range) {
  std::string keep = "FB#" + std::to_string(++varying_count_);
  builder_.save_framebuffer(keep, origin(range));
  saved_.insert(keep);
  return keep;
}

void Lowerer::update_varying_variable(const Binding& binding, const Assign& assign) {
  const std::string& name = binding.varying_name;
  if (!saved_.count(name))
    fail(assign.range, "varying variable is updated (" + std::string(lang::ast::assign_op_spelling(assign.op)) +
                           ") before it is assigned");
  compute_into_variable(
      name, [&] { return combined(builder_.variable(name), assign.op, *assign.value); }, assign.range);
}

NodeId Lowerer::combined(NodeId old, AssignOp op, const Expr& value) {
  switch (op) {
    case AssignOp::add: return builder_.add(old, varying(value));
    case AssignOp::subtract: return builder_.subtract(old, varying(value));
    case AssignOp::multiply: return builder_.multiply(old, varying(value));
    case AssignOp::divide:
      return depends_on_pixel(value) ? builder_.divide(old, varying(value)) : builder_.multiply(old, reciprocal(value));
    case AssignOp::assign: break;
  }
  MPSHADE_UNREACHABLE("an assignment that combines");
}

void Lowerer::execute(const Stmt& statement) {
  switch (statement.kind) {
    case NodeKind::Block:
      for (const StmtPtr& inner : static_cast<const Block&>(statement).statements) execute(*inner);
      return;
    case NodeKind::VarDecl: return declare(static_cast<const VarDecl&>(statement));
    case NodeKind::Assign: spend(statement.range); return assign(static_cast<const Assign&>(statement));
    case NodeKind::If: return lower_if(static_cast<const If&>(statement));
    case NodeKind::Repeat: {
      const auto& loop = static_cast<const Repeat&>(statement);
      if (loop.count->type.is_varying()) fail(loop.count->range, "mpshade does not lower a varying repeat count yet");
      double times = std::max(
          0.0, std::floor(fixed(evaluate(*loop.count), loop.count->range, "parameter repeat count").current.scalar()));
      if (!loop.body) return;
      for (double i = 0; i < times; ++i) {
        spend(statement.range);
        execute(*loop.body);
      }
      return;
    }
    case NodeKind::While: {
      const auto& loop = static_cast<const While&>(statement);
      Relation relation = varying_relation(*loop.condition);
      builder_.begin_while(relation, 1000, origin(statement.range));
      ++varying_depth_;
      if (loop.body) execute(*loop.body);
      --varying_depth_;
      builder_.end_while();
      return;
    }
    case NodeKind::Return: {
      // Only a shader's own body reaches here (functions handle their returns when inlined).
      const auto& ret = static_cast<const Return&>(statement);
      if (ret.value && ret.value->type.is_varying()) lower_return_into_framebuffer(*ret.value, ret.range);
      return;
    }
    case NodeKind::CallStmt: {
      const auto& call = static_cast<const CallStmt&>(statement);
      const auto* builtin = call.call->kind == NodeKind::Call ? static_cast<const Call&>(*call.call).builtin : nullptr;
      if (!builtin || builtin->function != BuiltinFunction::setupLight)
        fail(statement.range, "mpshade lowers only setupLight(n) as a call statement");
      setup_light(static_cast<const Call&>(*call.call));
      return;
    }
    default: fail(statement.range, std::string("mpshade cannot lower a ") + node_kind_name(statement.kind));
  }
}

void Lowerer::lower_return_into_framebuffer(const Expr& value, const lang::SourceRange& range) {
  const Expr* inner = &value;
  while (inner->kind == NodeKind::Convert && static_cast<const Convert*>(inner)->operand->type.is_varying())
    inner = static_cast<const Convert*>(inner)->operand.get();
  if (inner->kind == NodeKind::VariableRef && static_cast<const VariableRef*>(inner)->name == "FB") return;
  builder_.assign_framebuffer(varying(value), origin(range));
}

void Lowerer::lower_if(const If& branch) {
  if (!branch.condition->type.is_varying()) {
    // Parameter conditions take the branch of the current values.
    Operand condition = fixed(evaluate(*branch.condition), branch.condition->range, "parameter condition");
    const Stmt* taken = condition.current.truth() ? branch.then_branch.get() : branch.else_branch.get();
    if (taken) execute(*taken);
    return;
  }
  // A relation of varying floats leaves FB holding the compared value: each branch starts by putting FB back
  // (both branches, so an else is made when the source has none).
  std::string restore;
  const Expr& condition = *branch.condition;
  bool compound = condition.kind == NodeKind::Binary && lang::ast::is_logical(static_cast<const Binary&>(condition).op);
  Relation relation = compound ? varying_relation(condition) : single_relation(condition, &restore);
  auto put_back = [&] {
    if (!restore.empty()) builder_.assign_framebuffer(builder_.variable(restore), origin(branch.condition->range));
  };
  builder_.begin_if(relation, origin(branch.range));
  ++varying_depth_;
  put_back();
  if (branch.then_branch) execute(*branch.then_branch);
  if (branch.else_branch || !restore.empty()) {
    builder_.begin_else();
    put_back();
    if (branch.else_branch) execute(*branch.else_branch);
  }
  --varying_depth_;
  builder_.end_if();
}

Relation Lowerer::varying_relation(const Expr& condition) {
  if (condition.kind == NodeKind::Binary && lang::ast::is_logical(static_cast<const Binary&>(condition).op)) {
    const auto& compound = static_cast<const Binary&>(condition);
    Relation result = varying_relation(*compound.left);
    Relation next = varying_relation(*compound.right);
    if (!next.combined.empty()) {
      std::string outer = lang::ast::binary_op_spelling(compound.op);
      std::string inner = next.combined.front().connective == Connective::all_of ? "&&" : "||";
      fail(compound.right->range,
           "mpshade combines varying relations left to right into one stencil bit, so the right "
           "operand of " +
               outer +
               " must be a single relation: write the compound part "
               "first, e.g. (b " +
               inner + " c) " + outer + " a for a " + outer + " (b " + inner + " c)");
    }
    Connective connective = compound.op == BinaryOp::logical_and ? Connective::all_of : Connective::any_of;
    result.combined.push_back(
        CombinedRelation{connective, next.channel, next.comparison, next.value, next.parameter_slot});
    return result;
  }
  return single_relation(condition);
}

Relation Lowerer::single_relation(const Expr& condition, std::string* restore) {
  auto refuse = [&]() -> Relation {
    fail(condition.range,
         "mpshade lowers a varying condition as FB[channel] op value, with a uniform channel and a uniform "
         "or parameter value (isl+ also compares varying floats, in an if with one relation)");
  };
  if (condition.kind != NodeKind::Binary) return refuse();
  const auto& relation = static_cast<const Binary&>(condition);
  if (!is_comparison(relation.op)) return refuse();
  auto strip = [](const Expr* e) {
    while (e->kind == NodeKind::Convert) e = static_cast<const Convert*>(e)->operand.get();
    return e;
  };
  const Expr* left = strip(relation.left.get());
  const Expr* right = strip(relation.right.get());
  bool swapped = false;
  if (!left->type.is_varying()) {
    std::swap(left, right);
    swapped = true;
  }
  auto reads_framebuffer_channel = [&](const Expr* side) {
    if (side->kind != NodeKind::Index) return false;
    const Expr* base = strip(static_cast<const Index*>(side)->base.get());
    return base->kind == NodeKind::VariableRef && static_cast<const VariableRef*>(base)->name == "FB";
  };
  Relation result;
  result.comparison = comparison_of(relation.op, swapped);
  if (!right->type.is_varying() && reads_framebuffer_channel(left)) {
    const auto& channel_of = static_cast<const Index&>(*left);
    Operand channel = evaluate(*channel_of.index);
    if (channel.is_parameter()) return refuse();
    double ch = std::floor(channel.current.scalar());
    if (!(ch >= 0 && ch <= 3))
      fail(channel_of.index->range, "framebuffer channel index " + channel.current.to_string() + " is not 0 to 3");
    result.channel = static_cast<int>(ch);
  } else if (restore && program_.dialect == lang::Dialect::isl_plus && left->type.base == BaseType::float_) {
    // Computed into FB: a varying float holds its value in every channel, so channel 0 is the value.
    std::string keep = keep_framebuffer(condition.range);
    // Both varying: (e·½ + ½) − f·½ op ½, which stays in [0, 1] for e and f in [0, 1], so an rgba8 store
    // (which clamps) keeps its sign; e − f op 0 would clamp every negative difference to 0.
    NodeId compared = varying(*left);
    if (right->type.is_varying()) {
      NodeId half = builder_.constant({0.5, 0.5, 0.5, 0.5});
      compared = builder_.subtract(builder_.scale_bias(compared, {0.5, 0.5, 0.5, 0.5}, {0.5, 0.5, 0.5, 0.5}),
                                   builder_.multiply(varying(*right), half));
    }
    builder_.assign_framebuffer(compared, origin(condition.range));
    *restore = keep;
    result.channel = 0;
    if (right->type.is_varying()) {
      result.value = 0.5;
      return result;
    }
  } else {
    return refuse();
  }
  Operand value = evaluate(*right);
  result.value = value.current.scalar();
  if (value.is_parameter()) {
    auto compute = value.compute;
    result.parameter_slot =
        hidden_parameter("relation value", condition.range, [compute](const ParameterValues& values) {
          return pass::Colour{0, 0, 0, compute(values).scalar()};
        });
  }
  return result;
}

void Lowerer::assign(const Assign& assign) {
  if (assign.targets.size() > 1 && assign.value->type.is_varying())
    fail(assign.range, "a chained assignment of a varying value is not lowered by mpshade");
  const Expr& first_target = *assign.targets.front();
  if (first_target.type.is_varying()) return assign_varying(assign, first_target);
  Operand value = evaluate(*assign.value);
  for (const ExprPtr& target : assign.targets) store(*target, assign.op, value, assign.range);
}

void Lowerer::assign_varying(const Assign& assign, const Expr& target) {
  pass::SourceOrigin here = origin(assign.range);
  unsigned mask = 0xf;
  const Expr* root = &target;
  if (root->kind == NodeKind::ChannelMask) {
    mask = static_cast<const ChannelMask*>(root)->mask;
    root = static_cast<const ChannelMask*>(root)->base.get();
  }
  if (root->kind != NodeKind::VariableRef) fail(target.range, "mpshade cannot assign to this varying target");
  const auto& ref = static_cast<const VariableRef&>(*root);
  if (ref.name != "FB" || !ref.symbol || ref.symbol->kind != lang::ast::Symbol::Kind::predefined) {
    Binding* binding = slot(ref.symbol);
    if (!binding || binding->varying_name.empty()) fail(target.range, "unknown varying variable '" + ref.name + "'");
    MPSHADE_ASSERT(mask == 0xf, "the checker allows channel masks on FB only");
    if (assign.op != AssignOp::assign) return update_varying_variable(*binding, assign);
    assign_varying_variable(binding->varying_name, *assign.value, assign.range);
    return;
  }
  // FB = f(...): inline the varying function, which computes into FB.
  const Expr* value = assign.value.get();
  while (value->kind == NodeKind::Convert && static_cast<const Convert*>(value)->operand->type.is_varying())
    value = static_cast<const Convert*>(value)->operand.get();
  if (value->kind == NodeKind::Call && static_cast<const Call*>(value)->function) {
    if (assign.op != AssignOp::assign || mask != 0xf)
      fail(assign.range, "mpshade lowers a varying function call only as FB = f(...)");
    call_function(*static_cast<const Call*>(value)->function, *static_cast<const Call*>(value));
    return;
  }
  NodeId tree = assign.op == AssignOp::assign ? varying(*assign.value)
                                              : combined(builder_.framebuffer(), assign.op, *assign.value);
  if (mask != 0xf) tree = builder_.masked(builder_.framebuffer(), tree, mask);
  builder_.assign_framebuffer(tree, here);
}

void Lowerer::store(const Expr& target, AssignOp op, const Operand& value, const lang::SourceRange& range) {
  std::vector<const Index*> path;
  const Expr* root = &target;
  while (root->kind == NodeKind::Index) {
    path.push_back(static_cast<const Index*>(root));
    root = static_cast<const Index*>(root)->base.get();
  }
  if (root->kind != NodeKind::VariableRef) fail(target.range, "mpshade cannot assign to this target");
  const auto& ref = static_cast<const VariableRef&>(*root);
  bool is_predefined = ref.symbol && ref.symbol->kind == lang::ast::Symbol::Kind::predefined;
  Binding* binding = is_predefined ? nullptr : slot(ref.symbol);
  if (!is_predefined && !binding) fail(target.range, "unknown variable '" + ref.name + "'");
  if (varying_depth_ > (binding ? binding->varying_depth : 0))
    fail(range, "'" + ref.name +
                    "' is assigned under a varying condition: its value would differ per pixel, which mpshade "
                    "cannot hold in a uniform variable");
  std::vector<double> indexes;
  for (std::size_t i = path.size(); i-- > 0;) {
    Operand at = evaluate(*path[i]->index);
    if (at.is_parameter()) fail(path[i]->index->range, "mpshade needs a uniform index here, not a parameter one");
    indexes.push_back(at.current.scalar());
  }
  std::optional<Operand> current;
  if (is_predefined) {
    if (auto found = predefined_values_.find(ref.name); found != predefined_values_.end()) current = found->second;
  } else {
    current = binding->value;
  }
  BaseType base = target.type.base;
  lang::SourceRange where = target.range;
  Operand updated;
  if (!current && indexes.empty() && op == AssignOp::assign) {
    updated = lift({value}, [base](const std::vector<Value>& v) { return lang::convert_value(v[0], base); });
  } else {
    if (!current && !is_predefined && !indexes.empty() && op == AssignOp::assign && ref.symbol) {
      // Filling an array declared without initializer element by element (`uniform color t[3]; t[0] = ...`):
      // its other elements start at zero, as the reference starts every such variable (lang::zero_value).
      current = uniform(lang::zero_value(ref.symbol->type));
    } else if (!current) {
      if (!is_predefined) fail(target.range, "'" + ref.name + "' is used before it has a value");
      current = predefined(ref);
    }
    updated = lift({*current, value}, [indexes, op, base, where](const std::vector<Value>& v) {
      Value into = v[0];
      if (indexes.empty() && op == AssignOp::assign) return lang::convert_value(v[1], base);
      std::string problem = lang::store_value(into, indexes, op, lang::convert_value(v[1], base));
      if (!problem.empty()) fail(where, problem);
      return into;
    });
  }
  if (is_predefined) {
    predefined_values_[ref.name] = updated;
    if (ref.name == "lightVector") light_vector_assignments_.push_back(where);
  } else {
    binding->value = updated;
  }
}

}  // namespace mpshade::ir::lowering
