// The tree matcher on a hand-made machine description, with every optimal cover worked out by hand.
#include "core/select/tree_matcher.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace mpshade::select {
namespace {

// A small register machine in the style of the iburg paper's example.
enum Operator { Const, Fetch, Add, Load, Store };
enum Nonterminal { stmt, reg, addr, con };

RuleTable machine() {
  RuleTable table;
  table.operator_names = {"Const", "Fetch", "Add", "Load", "Store"};
  table.nonterminal_names = {"stmt", "reg", "addr", "con"};
  auto nt = Pattern::nonterminal;
  auto op = Pattern::op;
  table.rules = {
      {"con: Const", con, op(Const, {}), 0, {}},                                        // 0
      {"reg: con (load immediate)", reg, nt(con), 1, {}},                               // 1 chain
      {"addr: reg", addr, nt(reg), 0, {}},                                              // 2 chain
      {"addr: Add(reg, con) (indexed)", addr, op(Add, {nt(reg), nt(con)}), 0, {}},      // 3
      {"reg: Load(addr)", reg, op(Load, {nt(addr)}), 1, {}},                            // 4
      {"reg: Add(reg, reg)", reg, op(Add, {nt(reg), nt(reg)}), 1, {}},                  // 5
      {"reg: Add(reg, con) (add immediate)", reg, op(Add, {nt(reg), nt(con)}), 1, {}},  // 6
      {"reg: Fetch", reg, op(Fetch, {}), 0, {}},                                        // 7
      {"stmt: Store(addr, reg)", stmt, op(Store, {nt(addr), nt(reg)}), 1, {}},          // 8
  };
  return table;
}

// Builds a tree from (op, children) entries listed root first.
SubjectTree tree(std::vector<SubjectNode> nodes) { return {std::move(nodes), 0}; }

TEST(TreeMatcher, ChoosesTheCheapestCoverOfAStore) {
  // Store(Add(Fetch, Const), Load(Add(Fetch, Const))): both addresses fold into indexed addressing
  // (cost 0), the load costs 1 and the store 1: 2 in all. Without indexed addressing it would be 4.
  SubjectTree t = tree(
      {{Store, {1, 4}}, {Add, {2, 3}}, {Fetch, {}}, {Const, {}}, {Load, {5}}, {Add, {6, 7}}, {Fetch, {}}, {Const, {}}});
  RuleTable table = machine();
  Labels labels = label_tree(table, t);
  std::optional<Cover> cover = reduce_tree(table, t, labels, stmt);
  ASSERT_TRUE(cover);
  EXPECT_EQ(cover->cost, 2);
  EXPECT_EQ(cover->rule, 8);
  ASSERT_EQ(cover->operands.size(), 2u);
  EXPECT_EQ(cover->operands[0].rule, 3);  // the address: indexed
  EXPECT_EQ(cover->operands[1].rule, 4);  // the value: a load
  EXPECT_EQ(cover->operands[1].operands[0].rule, 3);
}

TEST(TreeMatcher, ChainRulesReachNonterminalsNoPatternNames) {
  // A constant as a register needs the chain reg ← con (cost 1); as an address, addr ← reg ← con (1).
  SubjectTree t = tree({{Const, {}}});
  RuleTable table = machine();
  Labels labels = label_tree(table, t);
  EXPECT_EQ(labels.cost[0][con], 0);
  EXPECT_EQ(labels.cost[0][reg], 1);
  EXPECT_EQ(labels.cost[0][addr], 1);
  EXPECT_EQ(labels.rule[0][addr], 2);
  std::optional<Cover> cover = reduce_tree(table, t, labels, addr);
  ASSERT_TRUE(cover);
  EXPECT_EQ(cover->rule, 2);
  EXPECT_EQ(cover->operands.at(0).rule, 1);
  EXPECT_EQ(cover->operands.at(0).operands.at(0).rule, 0);
}

TEST(TreeMatcher, TiesGoToTheEarlierRule) {
  // Add(Fetch, Const) as reg: rule 5 via reg ← con costs 1 + 1 = 2; rule 6 costs 1. Rule 6 wins on cost.
  // With rule 6 made as expensive as rule 5's total, the tie goes to rule 5, listed first.
  SubjectTree t = tree({{Add, {1, 2}}, {Fetch, {}}, {Const, {}}});
  RuleTable table = machine();
  EXPECT_EQ(label_tree(table, t).rule[0][reg], 6);
  table.rules[6].cost = 2;
  EXPECT_EQ(label_tree(table, t).rule[0][reg], 5);
  EXPECT_EQ(label_tree(table, t).cost[0][reg], 2);
}

TEST(TreeMatcher, DynamicCostCanRemoveARule) {
  SubjectTree t = tree({{Add, {1, 2}}, {Fetch, {}}, {Const, {}}});
  RuleTable table = machine();
  table.rules[6].dynamic_cost = [](const SubjectTree&, int) -> std::optional<double> { return std::nullopt; };
  Labels labels = label_tree(table, t);
  EXPECT_EQ(labels.rule[0][reg], 5);
  EXPECT_EQ(labels.cost[0][reg], 2);
}

TEST(TreeMatcher, NoCoverIsReportedNotInvented) {
  SubjectTree t = tree({{Load, {1}}, {Const, {}}});  // a Load cannot be a statement in this machine
  RuleTable table = machine();
  Labels labels = label_tree(table, t);
  EXPECT_FALSE(reduce_tree(table, t, labels, stmt));
  EXPECT_TRUE(reduce_tree(table, t, labels, reg));
}

TEST(TreeMatcher, DeepTreesDoNotOverflowTheStack) {
  // Add(Add(…Add(Fetch, Const)…, Const), Const), 20000 levels: each level is one add-immediate.
  constexpr int depth = 20000;
  // Node 2·level is the Add of that level, 2·level + 1 its Const, 2·depth the innermost Fetch.
  SubjectTree t;
  for (int level = 0; level < depth; ++level) {
    t.nodes.push_back({Add, {2 * level + 2, 2 * level + 1}});
    t.nodes.push_back({Const, {}});
  }
  t.nodes.push_back({Fetch, {}});
  t.root = 0;
  RuleTable table = machine();
  Labels labels = label_tree(table, t);
  std::optional<Cover> cover = reduce_tree(table, t, labels, reg);
  ASSERT_TRUE(cover);
  EXPECT_EQ(cover->cost, depth);
}

TEST(TreeMatcher, ExplainListsRulesWithCosts) {
  SubjectTree t = tree({{Add, {1, 2}}, {Fetch, {}}, {Const, {}}});
  RuleTable table = machine();
  Labels labels = label_tree(table, t);
  EXPECT_EQ(format_cover(table, *reduce_tree(table, t, labels, reg)),
            "reg: Add(reg, con) (add immediate)  [node 0, cost 1]\n"
            "  reg: Fetch  [node 1, cost 0]\n"
            "  con: Const  [node 2, cost 0]\n");
}

TEST(TreeMatcher, CommutedVariantsSwapEveryCommutativeOperatorOnce) {
  auto nt = Pattern::nonterminal;
  auto op = Pattern::op;
  const auto add_commutes = [](int symbol) { return symbol == Add; };
  // Add(Add(reg, con), Fetch): the inner and the outer Add each in two orders, 2 × 2 = 4 patterns, the written
  // one first.
  const Pattern written = op(Add, {op(Add, {nt(reg), nt(con)}), op(Fetch, {})});
  const std::vector<Pattern> variants = commuted_variants(written, add_commutes);
  ASSERT_EQ(variants.size(), 4u);
  EXPECT_EQ(variants[0], written);
  const Pattern swapped_both = op(Add, {op(Fetch, {}), op(Add, {nt(con), nt(reg)})});
  EXPECT_NE(std::find(variants.begin(), variants.end(), swapped_both), variants.end());
  // Identical operands give one pattern, not two equal ones; an operator that does not commute is kept as it is.
  EXPECT_EQ(commuted_variants(op(Add, {nt(reg), nt(reg)}), add_commutes).size(), 1u);
  EXPECT_EQ(commuted_variants(op(Store, {nt(addr), nt(reg)}), add_commutes).size(), 1u);
}

}  // namespace
}  // namespace mpshade::select
