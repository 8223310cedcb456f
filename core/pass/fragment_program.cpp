// Walks of a fragment program and the arity of its operations (pass.h, target glsl).
#include "core/pass/pass.h"
#include "core/support/internal_error.h"

namespace mpshade::pass {

namespace {

void collect_tree(const FragmentProgram& program, int node, const SourceOrigin& origin,
                  std::vector<std::pair<const FragmentNode*, SourceOrigin>>& out) {
  const FragmentNode& current = program.nodes.at(static_cast<std::size_t>(node));
  for (int operand : current.operands)
    if (operand >= 0) collect_tree(program, operand, origin, out);
  out.emplace_back(&current, origin);
}

void collect_block(const FragmentProgram& program, const std::vector<FragmentStatement>& block,
                   std::vector<std::pair<const FragmentNode*, SourceOrigin>>& out) {
  for (const FragmentStatement& statement : block) {
    if (const auto* assign = std::get_if<FragmentAssign>(&statement)) {
      collect_tree(program, assign->node, assign->origin, out);
    } else if (const auto* branch = std::get_if<FragmentIf>(&statement)) {
      collect_block(program, branch->then_branch, out);
      collect_block(program, branch->else_branch, out);
    } else if (const auto* loop = std::get_if<FragmentLoop>(&statement)) {
      collect_block(program, loop->body, out);
    }
  }
}

}  // namespace

int operand_count(FragmentOperation operation) {
  switch (operation) {
    case FragmentOperation::source:
    case FragmentOperation::framebuffer:
    case FragmentOperation::variable: return 0;
    case FragmentOperation::lookup:
    case FragmentOperation::transform:
    case FragmentOperation::scale_bias:
    case FragmentOperation::clamp:
    case FragmentOperation::dependent_read: return 1;
    case FragmentOperation::add:
    case FragmentOperation::subtract:
    case FragmentOperation::multiply:
    case FragmentOperation::minimum:
    case FragmentOperation::maximum:
    case FragmentOperation::blend:
    case FragmentOperation::over:
    case FragmentOperation::under:
    case FragmentOperation::masked: return 2;
  }
  MPSHADE_UNREACHABLE("FragmentOperation");
}

std::vector<std::pair<const FragmentNode*, SourceOrigin>> nodes_with_origins(const FragmentProgram& program) {
  std::vector<std::pair<const FragmentNode*, SourceOrigin>> out;
  collect_block(program, program.body, out);
  return out;
}

}  // namespace mpshade::pass
