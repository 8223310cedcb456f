// Optimal tree-pattern matching by dynamic programming: label bottom-up, reduce top-down, chain rules —
// the instruction selector of iburg (Fraser, Hanson, Proebsting 1992), as the seed paper's section 2.3
// uses it to choose passes.
//
// A rule table is a machine description: each rule rewrites a pattern (an operator with sub-patterns,
// or a bare nonterminal for a chain rule) into a nonterminal at a cost. The labeller computes, for
// every node and nonterminal, the cheapest rule that derives the node's subtree as that nonterminal;
// the reducer reads the cheapest cover off the labels from a goal nonterminal at the root. Ties go to
// the rule that comes first in the table, so covers are deterministic. Costs may depend on the node
// (iburg's dynamic costs): a rule whose cost function returns nullopt does not apply there.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace mpshade::select {

// The tree to cover, flattened: nodes refer to their children by index.
struct SubjectNode {
  int op = 0;
  std::vector<int> children;
};
struct SubjectTree {
  std::vector<SubjectNode> nodes;
  int root = 0;
};

// A pattern: either an operator with one sub-pattern per child, or a nonterminal leaf.
struct Pattern {
  bool is_nonterminal = false;
  int symbol = 0;  // operator or nonterminal
  std::vector<Pattern> children;

  static Pattern nonterminal(int symbol) { return {true, symbol, {}}; }
  static Pattern op(int symbol, std::vector<Pattern> children = {}) { return {false, symbol, std::move(children)}; }
};

struct Rule {
  std::string name;  // shown by --explain, e.g. "fb: Multiply(fb, geom) — modulate by blending"
  int result = 0;    // the nonterminal this rule derives
  Pattern pattern;
  double cost = 0;
  // Optional per-node cost: nullopt means the rule does not apply at that node. Gets the node index
  // of the pattern's root.
  std::function<std::optional<double>(const SubjectTree&, int node)> dynamic_cost;
};

// Every distinct pattern obtained from `pattern` by swapping the two operands of any of its binary operators
// for which `commutes(operator)` holds, `pattern` itself first (as TableGen expands SDNPCommutative). A rule
// table writes each rule once and adds these variants right after it, so ties still go to the written order.
std::vector<Pattern> commuted_variants(const Pattern& pattern, const std::function<bool(int op)>& commutes);

bool operator==(const Pattern& a, const Pattern& b);

struct RuleTable {
  std::vector<std::string> operator_names;
  std::vector<std::string> nonterminal_names;
  std::vector<Rule> rules;
};

inline constexpr double no_cover = std::numeric_limits<double>::infinity();

// For every node and nonterminal: the cheapest cost and the rule achieving it (−1: none).
struct Labels {
  std::vector<std::vector<double>> cost;  // [node][nonterminal]
  std::vector<std::vector<int>> rule;     // [node][nonterminal]
};

// Labels every node of the tree bottom-up (children before parents), closing over chain rules.
Labels label_tree(const RuleTable& table, const SubjectTree& tree);

// One step of the chosen cover: `rule` applied at `node`, with the covers of the nonterminal leaves
// of its pattern in `operands`, in the pattern's left-to-right order.
struct Cover {
  int rule = 0;
  int node = 0;
  double cost = 0;  // of this whole sub-cover
  std::vector<Cover> operands;
};

// The cheapest cover of the tree as `goal`; nullopt when no derivation exists.
std::optional<Cover> reduce_tree(const RuleTable& table, const SubjectTree& tree, const Labels& labels, int goal);

// The cover as an indented tree of rule names and costs, for `mpshade compile --explain`.
std::string format_cover(const RuleTable& table, const Cover& cover);

}  // namespace mpshade::select
