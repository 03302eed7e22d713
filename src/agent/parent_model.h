// The parent agent's model over its children (the paper's section 4.4; docs/design-notes.md
// "Hierarchy"): pure computation, knowing the children only through their state spaces and
// models.
//
// Its state is the tuple of the children's states, one product state per combination,
// numbered with the last child varying fastest. Its actions from a product state are every
// child's actions from its own state, one child moving while the others hold: child 0's k_0
// actions first, then child 1's, and so on; action (c, a) aims at the product state with
// child c's state replaced by its goal. The product is a plain StateSpace (samples: the
// children's side by side), so TransitionModel and value_iteration work on it unchanged.
//
// What the parent learns: for each child's *interesting* state-actions (chosen once, e.g.
// the most tried, interesting_state_actions), the outcome conditioned on the other
// children's states, by Algorithm 1 with Algorithm 2's optimistic start on its own
// distributions. Every other action's outcome is its child's T, lifted to the product (the
// child's outcome in its place, the others where they were): the compression, which
// treats the boring actions as independent of the other children. product_model() makes
// the model to plan and explore with from the two, reading the children's current models.
//
// Children's spaces must not have grown (their actions must be k for every state). Invalid
// arguments throw std::invalid_argument with a one-line message.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "agent/state_space.h"
#include "agent/transition_model.h"

namespace curious::agent {

// How a child's interesting state-actions are chosen.
enum class InterestingBy {
  kTries,   // real tries: the paper's "most frequently selected"
  kReward,  // the intrinsic reward when chosen (late reward: the slowly decaying ones)
};
// "tries" or "reward"; parse_interesting_by throws std::invalid_argument for others.
const char* interesting_by_name(InterestingBy by);
InterestingBy parse_interesting_by(std::string_view name);

struct InterestingRule {
  InterestingBy by = InterestingBy::kTries;
  // Interesting: at or above this percentile (0-100, linear interpolation between the
  // sorted values) of the child's state-actions' tries or rewards, and above their least,
  // so that a child whose values are all equal has none.
  double percentile = 95.0;
};

// The dense state-action indices of `child` that the rule calls interesting, ascending. May
// be empty (all equal). Throws for a percentile outside [0, 100].
std::vector<int> interesting_state_actions(const TransitionModel& child,
                                           const InterestingRule& rule);

class ParentModel {
 public:
  // children: the children's spaces, in order; interesting[c]: child c's interesting dense
  // state-action indices, ascending, distinct, in range, at least one per child.
  ParentModel(std::vector<StateSpace> children, std::vector<std::vector<int>> interesting);

  // The product space.
  const StateSpace& space() const { return learned_.space(); }
  int num_children() const { return static_cast<int>(children_.size()); }
  const StateSpace& child_space(int c) const;
  std::span<const int> interesting(int c) const;

  // The product state of the children's states (one per child) and back.
  int product_state(std::span<const int> child_states) const;
  std::vector<int> child_states(int x) const;

  // Which child a parent action moves, and with which of its own actions.
  struct ChildAction {
    int child = 0;
    int action = 0;
  };
  ChildAction child_action(int x, int a) const;
  // Whether the parent learns (x, a): its child's state-action is interesting.
  bool learned(int x, int a) const;

  // A parent transition: (x, a) tried, the children ended in x_next. Updates the parent's
  // distribution of a learned (x, a) by Algorithm 1 and returns its new reward; returns 0
  // and changes nothing for a boring one, which the parent does not learn.
  double observe(int x, int a, int x_next);

  // The parent's own distributions (optimistic start included) and counts. Meaningful
  // only for the learned state-actions; product_model() is the whole model.
  const TransitionModel& learned_model() const { return learned_; }
  // Per product state-action (dense index): the parent's reward for a learned one, 0 for
  // a boring one (there is nothing for the parent to learn there).
  std::vector<double> rewards() const;
  // The model to plan and explore with: the learned state-actions' distributions and
  // tries from the parent, every other one's from its child's model (one per child, on
  // child_space(c)), lifted. Visits are the parent's.
  TransitionModel product_model(std::span<const TransitionModel* const> children) const;

  // The learned state-actions, dense product indices, ascending.
  std::span<const int> learned_state_actions() const { return learned_list_; }

 private:
  std::vector<StateSpace> children_;
  std::vector<std::vector<int>> interesting_;
  std::vector<int> stride_;        // per child: product-index step of one of its states
  std::vector<int> action_start_;  // per child: its first action among a state's
  TransitionModel learned_;        // on the product space
  std::vector<char> is_learned_;   // per product state-action
  std::vector<int> learned_list_;
};

}  // namespace curious::agent
