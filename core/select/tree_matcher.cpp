// The labeller and the reducer of the tree matcher (see tree_matcher.h).
#include "core/select/tree_matcher.h"

#include <cstdio>

#include "core/support/internal_error.h"

namespace mpshade::select {

namespace {

// Whether `pattern` matches at `node`, and at what cost of its nonterminal leaves (from the labels of
// the nodes below, which are complete because labelling goes bottom-up).
std::optional<double> match_cost(const Pattern& pattern, const SubjectTree& tree, int node, const Labels& labels) {
  if (pattern.is_nonterminal) {
    double cost = labels.cost[static_cast<size_t>(node)][static_cast<size_t>(pattern.symbol)];
    if (cost == no_cover) return std::nullopt;
    return cost;
  }
  const SubjectNode& subject = tree.nodes[static_cast<size_t>(node)];
  if (subject.op != pattern.symbol || subject.children.size() != pattern.children.size()) return std::nullopt;
  double total = 0;
  for (size_t i = 0; i < pattern.children.size(); ++i) {
    std::optional<double> child = match_cost(pattern.children[i], tree, subject.children[i], labels);
    if (!child) return std::nullopt;
    total += *child;
  }
  return total;
}

std::optional<double> rule_cost(const Rule& rule, const SubjectTree& tree, int node) {
  if (!rule.dynamic_cost) return rule.cost;
  return rule.dynamic_cost(tree, node);
}

void label_node(const RuleTable& table, const SubjectTree& tree, int node, Labels& labels) {
  auto& costs = labels.cost[static_cast<size_t>(node)];
  auto& rules = labels.rule[static_cast<size_t>(node)];
  // Base rules: patterns rooted at an operator.
  for (size_t r = 0; r < table.rules.size(); ++r) {
    const Rule& rule = table.rules[r];
    if (rule.pattern.is_nonterminal) continue;
    std::optional<double> leaves = match_cost(rule.pattern, tree, node, labels);
    if (!leaves) continue;
    std::optional<double> own = rule_cost(rule, tree, node);
    if (!own) continue;
    double total = *own + *leaves;
    size_t result = static_cast<size_t>(rule.result);
    if (total < costs[result]) {  // strict: the earlier rule keeps a tie
      costs[result] = total;
      rules[result] = static_cast<int>(r);
    }
  }
  // Chain rules (nonterminal ← nonterminal) until nothing improves; each pass can only lower costs and
  // there are finitely many nonterminals, so at most one pass per nonterminal changes anything.
  for (size_t round = 0; round <= table.nonterminal_names.size(); ++round) {
    bool changed = false;
    for (size_t r = 0; r < table.rules.size(); ++r) {
      const Rule& rule = table.rules[r];
      if (!rule.pattern.is_nonterminal) continue;
      double from = costs[static_cast<size_t>(rule.pattern.symbol)];
      if (from == no_cover) continue;
      std::optional<double> own = rule_cost(rule, tree, node);
      if (!own) continue;
      double total = *own + from;
      size_t result = static_cast<size_t>(rule.result);
      if (total < costs[result]) {
        costs[result] = total;
        rules[result] = static_cast<int>(r);
        changed = true;
      }
    }
    if (!changed) break;
  }
}

void collect_operands(const Pattern& pattern, const SubjectTree& tree, int node,
                      std::vector<std::pair<int, int>>& out) {
  if (pattern.is_nonterminal) {
    out.emplace_back(node, pattern.symbol);
    return;
  }
  const SubjectNode& subject = tree.nodes[static_cast<size_t>(node)];
  for (size_t i = 0; i < pattern.children.size(); ++i)
    collect_operands(pattern.children[i], tree, subject.children[i], out);
}

Cover reduce(const RuleTable& table, const SubjectTree& tree, const Labels& labels, int node, int goal) {
  int rule_index = labels.rule[static_cast<size_t>(node)][static_cast<size_t>(goal)];
  MPSHADE_ASSERT(rule_index >= 0, "reducing a node that has no cover for its goal");
  const Rule& rule = table.rules[static_cast<size_t>(rule_index)];
  Cover cover{rule_index, node, labels.cost[static_cast<size_t>(node)][static_cast<size_t>(goal)], {}};
  std::vector<std::pair<int, int>> operands;
  collect_operands(rule.pattern, tree, node, operands);
  for (const auto& [operand_node, nonterminal] : operands)
    cover.operands.push_back(reduce(table, tree, labels, operand_node, nonterminal));
  return cover;
}

void format(const RuleTable& table, const Cover& cover, int depth, std::string& out) {
  char cost[32];
  std::snprintf(cost, sizeof cost, "%g", cover.cost);
  out += std::string(static_cast<size_t>(depth) * 2, ' ') + table.rules[static_cast<size_t>(cover.rule)].name +
         "  [node " + std::to_string(cover.node) + ", cost " + cost + "]\n";
  for (const Cover& operand : cover.operands) format(table, operand, depth + 1, out);
}

}  // namespace

Labels label_tree(const RuleTable& table, const SubjectTree& tree) {
  size_t nonterminals = table.nonterminal_names.size();
  Labels labels;
  labels.cost.assign(tree.nodes.size(), std::vector<double>(nonterminals, no_cover));
  labels.rule.assign(tree.nodes.size(), std::vector<int>(nonterminals, -1));
  // Children before parents: an explicit post-order walk, so deep trees cannot overflow the stack.
  std::vector<std::pair<int, bool>> stack = {{tree.root, false}};
  std::vector<bool> done(tree.nodes.size(), false);
  while (!stack.empty()) {
    auto [node, expanded] = stack.back();
    stack.pop_back();
    MPSHADE_ASSERT(node >= 0 && static_cast<size_t>(node) < tree.nodes.size(), "subject tree child out of range");
    if (done[static_cast<size_t>(node)]) continue;
    if (expanded) {
      label_node(table, tree, node, labels);
      done[static_cast<size_t>(node)] = true;
      continue;
    }
    stack.emplace_back(node, true);
    for (int child : tree.nodes[static_cast<size_t>(node)].children) stack.emplace_back(child, false);
  }
  return labels;
}

std::optional<Cover> reduce_tree(const RuleTable& table, const SubjectTree& tree, const Labels& labels, int goal) {
  if (labels.rule[static_cast<size_t>(tree.root)][static_cast<size_t>(goal)] < 0) return std::nullopt;
  return reduce(table, tree, labels, tree.root, goal);
}

std::string format_cover(const RuleTable& table, const Cover& cover) {
  std::string out;
  format(table, cover, 0, out);
  return out;
}

bool operator==(const Pattern& a, const Pattern& b) {
  return a.is_nonterminal == b.is_nonterminal && a.symbol == b.symbol && a.children == b.children;
}

std::vector<Pattern> commuted_variants(const Pattern& pattern, const std::function<bool(int op)>& commutes) {
  if (pattern.is_nonterminal || pattern.children.empty()) return {pattern};
  // Every combination of the children's variants, then, for a commutative binary operator, each swapped.
  std::vector<std::vector<Pattern>> combinations{{}};
  for (const Pattern& child : pattern.children) {
    std::vector<std::vector<Pattern>> extended;
    for (const std::vector<Pattern>& prefix : combinations) {
      for (const Pattern& variant : commuted_variants(child, commutes)) {
        extended.push_back(prefix);
        extended.back().push_back(variant);
      }
    }
    combinations = std::move(extended);
  }
  std::vector<Pattern> variants;
  auto add = [&](std::vector<Pattern> children) {
    Pattern candidate = Pattern::op(pattern.symbol, std::move(children));
    for (const Pattern& existing : variants)
      if (existing == candidate) return;
    variants.push_back(std::move(candidate));
  };
  for (const std::vector<Pattern>& children : combinations) add(children);
  if (pattern.children.size() == 2 && commutes(pattern.symbol)) {
    for (const std::vector<Pattern>& children : combinations) add({children[1], children[0]});
  }
  return variants;
}

}  // namespace mpshade::select
