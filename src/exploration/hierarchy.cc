#include "exploration/hierarchy.h"

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace curious::experiments {
namespace {

std::vector<agent::StateSpace> spaces_of(const std::vector<const AgentStepper*>& children) {
  std::vector<agent::StateSpace> spaces;
  for (const AgentStepper* child : children) spaces.push_back(child->space());
  return spaces;
}

std::vector<const agent::TransitionModel*> models_of(const std::vector<AgentStepper*>& children) {
  std::vector<const agent::TransitionModel*> models;
  for (const AgentStepper* child : children) models.push_back(&child->explorer().model());
  return models;
}

// 95 as "95", 97.5 as "97.5".
std::string percentile_text(double percentile) {
  std::ostringstream out;
  out << percentile;
  return out.str();
}

std::vector<const AgentStepper*> read_only(const std::vector<AgentStepper*>& children) {
  return {children.begin(), children.end()};
}

}  // namespace

ParentRun::ParentRun(HierarchySpec spec, std::vector<int> child_agents, std::uint64_t seed,
                     agent::ValueIterationOptions options)
    : spec_(std::move(spec)),
      child_agents_(std::move(child_agents)),
      explorer_(spec_.explorer, seed, options) {
  if (child_agents_.size() != spec_.children.size() || child_agents_.empty()) {
    throw std::invalid_argument("hierarchy: " + std::to_string(child_agents_.size()) +
                                " agents for " + std::to_string(spec_.children.size()) +
                                " children");
  }
}

bool ParentRun::ready(const std::vector<const AgentStepper*>& children) const {
  for (const AgentStepper* child : children) {
    const AgentCounts& c = child->counts();
    if (spec_.start_after ? c.transitions < *spec_.start_after : !c.first_full_coverage) {
      return false;
    }
  }
  return true;
}

void ParentRun::begin(const std::vector<const AgentStepper*>& children) {
  std::vector<std::vector<int>> interesting;
  for (size_t c = 0; c < children.size(); ++c) {
    interesting.push_back(
        agent::interesting_state_actions(children[c]->explorer().model(), spec_.interesting));
    if (interesting.back().empty()) {
      throw std::invalid_argument(
          "hierarchy: agent '" + spec_.children[c] + "' has no interesting state-action: none " +
          "has more " + agent::interesting_by_name(spec_.interesting.by) +
          " than its least at the " + percentile_text(spec_.interesting.percentile) +
          "th percentile or above, after " + std::to_string(children[c]->counts().transitions) +
          " transitions; start the parent later (hierarchy.start_after) or lower "
          "hierarchy.interesting.percentile");
    }
  }
  model_.emplace(spaces_of(children), std::move(interesting));
  counts_.began_after.clear();
  for (const AgentStepper* child : children) {
    counts_.began_after.push_back(child->counts().transitions);
  }
}

int ParentRun::product_state(const std::vector<AgentStepper*>& children) const {
  std::vector<int> states;
  for (const AgentStepper* child : children) states.push_back(child->state());
  return model_->product_state(states);
}

void ParentRun::start(reactive::ReactiveController& controller,
                      const std::vector<AgentStepper*>& children) {
  if (!model_) throw std::logic_error("hierarchy: the parent acts before it began");
  state_ = product_state(children);
  const std::vector<const agent::TransitionModel*> models = models_of(children);
  action_ = explorer_.choose_action(*model_, models, state_);
  goal_ = model_->space().goal(state_, action_);
  const agent::ParentModel::ChildAction move = model_->child_action(state_, action_);
  children[move.child]->start(controller, move.action);
  moving_child_ = move.child;
  under_way_ = true;
}

void ParentRun::count(const TransitionRow& row) {
  ++counts_.transitions;
  if (row.ending == "settled") ++counts_.settled;
  if (row.ending == "blocked") ++counts_.blocked;
  if (row.ending == "timeout") ++counts_.timeouts;
  if (row.outcome != row.goal) ++counts_.deflected;
  counts_.robot_s += row.duration_s;
}

TransitionRow ParentRun::finish(const reactive::ActionOutcome& outcome,
                                const std::vector<AgentStepper*>& children) {
  const AgentTransition t = children[moving_child_]->finish_moved(outcome);
  TransitionRow row;
  row.agent = kParentAgent;
  row.state = state_;
  row.action = action_;
  row.goal = goal_;
  row.outcome = product_state(children);
  row.ending = reactive::action_end_name(t.end);
  row.start_robot_s = t.start_robot_s;
  row.duration_s = t.duration_s;
  row.start_deg = t.start_deg;
  row.final_deg = t.final_deg;
  row.reward = model_->observe(state_, action_, row.outcome);
  count(row);
  row.n = counts_.transitions;
  under_way_ = false;
  return row;
}

void ParentRun::replay(const TransitionRow& row, const std::vector<AgentStepper*>& children) {
  if (!model_) begin(read_only(children));
  const std::string where = "parent transition " + std::to_string(row.n);
  const int x = product_state(children);
  if (row.n != counts_.transitions + 1 || row.state != x) {
    throw std::invalid_argument(where + " does not follow the one before it");
  }
  const agent::ParentModel::ChildAction move = model_->child_action(row.state, row.action);
  if (row.goal != model_->space().goal(row.state, row.action) || row.outcome < 0 ||
      row.outcome >= model_->space().num_states()) {
    throw std::invalid_argument(where + " names a goal or an outcome the parent does not have");
  }
  const std::vector<int> from = model_->child_states(row.state);
  const std::vector<int> to = model_->child_states(row.outcome);
  for (size_t c = 0; c < children.size(); ++c) {
    if (static_cast<int>(c) != move.child && from[c] != to[c]) {
      throw std::invalid_argument(where + " moves a child it did not command");
    }
  }
  AgentTransition moved;
  moved.state = from[move.child];
  moved.next_state = to[move.child];
  children[move.child]->replay_moved(moved);
  model_->observe(row.state, row.action, row.outcome);
  count(row);
  state_ = row.state;
  action_ = row.action;
  goal_ = row.goal;
}

void ParentRun::save_state(common::StateWriter& out) const {
  out.tag("parent");
  out.put(explorer_.save_state());
  out.put<int>(turn_next_ ? 1 : 0);
  out.put<int>(under_way_ ? 1 : 0);
  out.put<int>(moving_child_);
  out.put<int>(state_);
  out.put<int>(action_);
  out.put<int>(goal_);
  out.put<int>(model_ ? 1 : 0);
  if (model_) {
    for (int c = 0; c < model_->num_children(); ++c) {
      const auto set = model_->interesting(c);
      out.put(std::vector<int>(set.begin(), set.end()));
    }
  }
}

void ParentRun::restore_state(common::StateReader& in, bool restore_explorer,
                              const std::vector<const AgentStepper*>& children) {
  in.expect("parent");
  const std::string generator = in.get_string();
  if (restore_explorer) {
    try {
      explorer_.restore_state(generator);
    } catch (const std::invalid_argument& e) {
      throw common::StateError(e.what());
    }
  }
  turn_next_ = in.get<int>() == 1;
  under_way_ = in.get<int>() == 1;
  moving_child_ = in.get<int>();
  state_ = in.get<int>();
  action_ = in.get<int>();
  goal_ = in.get<int>();
  const bool began = in.get<int>() == 1;
  // A parent that began after the last of its rows was committed: begin it as it did.
  if (began && !model_) begin(children);
  if (began != model_.has_value()) {
    throw common::StateError(
        "the parent's checkpoint and its transitions disagree on whether "
        "it began");
  }
  if (model_) {
    for (int c = 0; c < model_->num_children(); ++c) {
      const std::vector<int> stored = in.get_vector<int>();
      const auto set = model_->interesting(c);
      if (stored != std::vector<int>(set.begin(), set.end())) {
        throw common::StateError("the replayed interesting state-actions of '" + spec_.children[c] +
                                 "' differ from the checkpoint's");
      }
    }
  }
  if (under_way_ && (moving_child_ < 0 || moving_child_ >= static_cast<int>(children.size()))) {
    throw common::StateError("the parent's action under way moves no child");
  }
}

nlohmann::json ParentRun::summary(const std::vector<const AgentStepper*>& children) const {
  nlohmann::json section;
  section["children"] = spec_.children;
  section["explorer"] = agent::parent_explorer_name(spec_.explorer);
  section["interesting_by"] = agent::interesting_by_name(spec_.interesting.by);
  section["interesting_percentile"] = spec_.interesting.percentile;
  section["start_after"] =
      spec_.start_after ? nlohmann::json(*spec_.start_after) : nlohmann::json();
  section["began"] = began();
  section["began_after"] = counts_.began_after;
  section["transitions"] = counts_.transitions;
  section["settled"] = counts_.settled;
  section["blocked"] = counts_.blocked;
  section["timeouts"] = counts_.timeouts;
  section["deflected"] = counts_.deflected;
  section["robot_seconds"] = counts_.robot_s;
  int product = 1;
  for (const AgentStepper* child : children) product *= child->space().num_states();
  section["product_states"] = product;
  if (model_) {
    nlohmann::json interesting = nlohmann::json::object();
    for (int c = 0; c < model_->num_children(); ++c) {
      const auto set = model_->interesting(c);
      interesting[spec_.children[c]] = std::vector<int>(set.begin(), set.end());
    }
    section["interesting"] = interesting;
    section["product_state_actions"] = model_->space().num_state_actions();
    section["learned_state_actions"] = model_->learned_state_actions().size();
    int tried = 0;
    for (int sa : model_->learned_state_actions()) tried += model_->learned_model().tries()[sa] > 0;
    section["learned_state_actions_tried"] = tried;
  }
  return section;
}

}  // namespace curious::experiments
