#include "evaluation/hand_target_trials.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "agent/parent_model.h"
#include "agent/value_iteration.h"
#include "common/json_file.h"
#include "common/parse_number.h"
#include "common/seed_streams.h"
#include "evaluation/run_model.h"
#include "exploration/hierarchy.h"
#include "exploration/part_agent.h"
#include "exploration/world.h"
#include "planning/planner.h"
#include "robot/mjcf.h"
#include "run_store/run_database.h"

namespace curious::evaluation {
namespace {

using Point = std::array<double, 3>;

double distance_m(const Point& a, const Point& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// The hand's position for a configuration of the robot: MuJoCo's forward kinematics on the
// world's model, in the frame of the robot's root body.
class HandKinematics {
 public:
  HandKinematics(const robot::MjcfSource& source, const std::string& hand,
                 const std::vector<std::string>& robot_joints)
      : model_(robot::load_mjcf(source)), data_(mj_makeData(model_.get())) {
    const mjModel* m = model_.get();
    hand_ = mj_name2id(m, mjOBJ_BODY, hand.c_str());
    if (hand_ < 0) throw std::invalid_argument("hand: the model has no body '" + hand + "'");
    for (const std::string& name : robot_joints) {
      const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
      if (joint < 0) throw std::runtime_error("the model has no joint '" + name + "'");
      address_.push_back(m->jnt_qposadr[joint]);
      dof_.push_back(m->jnt_dofadr[joint]);
      if (root_ < 0) {
        root_ = m->jnt_bodyid[joint];
        while (m->body_parentid[root_] != 0) root_ = m->body_parentid[root_];
      }
    }
  }

  Point position_m(std::span<const double> robot_q_deg) {
    const mjData* d = data_.get();
    pose(robot_q_deg);
    const double* p = d->xpos + 3 * hand_;
    const double* origin = d->xpos + 3 * root_;
    const double* r = d->xmat + 9 * root_;  // row-major, body to world
    Point out{};
    for (int i = 0; i < 3; ++i) {
      out[i] = r[0 + i] * (p[0] - origin[0]) + r[3 + i] * (p[1] - origin[1]) +
               r[6 + i] * (p[2] - origin[2]);
    }
    return out;
  }

  // d(hand position, base frame)/d(joint), metres per radian, for the robot joints
  // `joints` (indices into the robot's order), at `robot_q_deg`: row i is axis i.
  std::vector<std::vector<double>> jacobian(std::span<const double> robot_q_deg,
                                            const std::vector<int>& joints) {
    const mjModel* m = model_.get();
    mjData* d = data_.get();
    pose(robot_q_deg);
    mj_comPos(m, d);  // mj_jacBody reads the bodies' centres of mass
    std::vector<mjtNum> jacp(3 * m->nv);
    mj_jacBody(m, d, jacp.data(), nullptr, hand_);
    const double* r = d->xmat + 9 * root_;
    std::vector<std::vector<double>> out(3, std::vector<double>(joints.size()));
    for (size_t k = 0; k < joints.size(); ++k) {
      const int dof = dof_[joints[k]];
      for (int i = 0; i < 3; ++i) {
        out[i][k] =
            r[0 + i] * jacp[dof] + r[3 + i] * jacp[m->nv + dof] + r[6 + i] * jacp[2 * m->nv + dof];
      }
    }
    return out;
  }

 private:
  void pose(std::span<const double> robot_q_deg) {
    mjData* d = data_.get();
    for (size_t j = 0; j < address_.size(); ++j) d->qpos[address_[j]] = robot_q_deg[j] * mjPI / 180;
    mj_kinematics(model_.get(), d);
  }

  robot::MjModelPtr model_;
  robot::MjDataPtr data_;
  int hand_ = -1, root_ = -1;
  std::vector<int> address_, dof_;
};

// An inverse-kinematics solution for the hand at `target` over the children's learned
// joints, from `start_q_deg`: damped least squares on the Jacobian (lambda 0.01 m), each
// step at most 10 degrees a joint, joints kept in their ranges. Returns the robot
// configuration (the other joints as they start) and leaves `residual_m` the distance
// that remains.
std::vector<double> solve_ik(HandKinematics& kinematics, std::span<const double> start_q_deg,
                             const std::vector<int>& joints, const std::vector<double>& lower,
                             const std::vector<double>& upper, const Point& target,
                             double& residual_m) {
  std::vector<double> q(start_q_deg.begin(), start_q_deg.end());
  constexpr double kLambda2 = 1e-4;
  for (int iteration = 0; iteration < 300; ++iteration) {
    const Point p = kinematics.position_m(q);
    const double e[3] = {target[0] - p[0], target[1] - p[1], target[2] - p[2]};
    if (std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) < 1e-4) break;
    const auto j = kinematics.jacobian(q, joints);
    // (J J^T + lambda^2 I) y = e, a 3 x 3 system, by Cramer's rule.
    double a[3][3];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        a[r][c] = (r == c ? kLambda2 : 0.0);
        for (size_t k = 0; k < joints.size(); ++k) a[r][c] += j[r][k] * j[c][k];
      }
    }
    const auto det3 = [](const double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
             m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double det = det3(a);
    double y[3];
    for (int c = 0; c < 3; ++c) {
      double b[3][3];
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) b[r][k] = k == c ? e[r] : a[r][k];
      }
      y[c] = det3(b) / det;
    }
    for (size_t k = 0; k < joints.size(); ++k) {
      double step = (j[0][k] * y[0] + j[1][k] * y[1] + j[2][k] * y[2]) * 180.0 / mjPI;
      step = std::clamp(step, -10.0, 10.0);
      q[joints[k]] = std::clamp(q[joints[k]] + step, lower[k], upper[k]);
    }
  }
  residual_m = distance_m(kinematics.position_m(q), target);
  return q;
}

// What the run settles before any trial: its world, the children, their models and the
// parent's model as the run left it.
struct Setup {
  spec::ExperimentSpec spec;
  std::vector<experiments::AgentSpec> children;
  std::vector<agent::LoadedModel> models;
  std::unique_ptr<agent::ParentModel> parent;  // null: one flat agent, children[0]
  int parent_transitions = 0;
  std::string hand;  // a body of the world's model

  // The planner's space, and its states and actions in the children's terms; a flat agent
  // is its own one child.
  const agent::StateSpace& space() const { return parent ? parent->space() : models[0].space(); }
  std::vector<int> child_states(int x) const {
    return parent ? parent->child_states(x) : std::vector<int>{x};
  }
  int state_of(const std::vector<int>& states) const {
    return parent ? parent->product_state(states) : states[0];
  }
  agent::ParentModel::ChildAction move_of(int x, int a) const {
    return parent ? parent->child_action(x, a) : agent::ParentModel::ChildAction{0, a};
  }
};

std::vector<int> interesting_of(const nlohmann::json& parent, const std::string& child,
                                const std::string& path) {
  const nlohmann::json& sets =
      common::require(parent, "interesting", nlohmann::json::value_t::object, path, "parent: ");
  const nlohmann::json& set =
      common::require(sets, child, nlohmann::json::value_t::array, path, "parent.interesting: ");
  std::vector<int> out;
  for (const nlohmann::json& sa : set) {
    if (!sa.is_number_integer()) {
      throw std::runtime_error(path + ": parent.interesting." + child +
                               " must list state-action indices");
    }
    out.push_back(sa.get<int>());
  }
  return out;
}

// A body's name in the world's model: the robot's name for it (its description's bodies:,
// "right_hand" -> "r_hand"), or the name itself.
std::string body_name(const spec::ExperimentSpec& spec, const std::string& name) {
  for (const auto& [alias, body] : spec.world.robot.bodies) {
    if (alias == name) return body;
  }
  return name;
}

// A run without a parent: one agent (options.agent) plans with its own model, as the flat
// baseline over the torso's and the arm's joints does.
Setup resolve_flat(const HandTargetOptions& options, Setup setup) {
  if (options.agent.empty()) {
    throw std::invalid_argument("agent: the run in '" + options.run_dir +
                                "' has no parent agent (hierarchy:); name the agent that plans "
                                "the reach");
  }
  if (options.hand.empty()) {
    throw std::invalid_argument("hand: a run without a parent agent names no hand; give one");
  }
  const auto agent = std::find_if(setup.spec.agents.begin(), setup.spec.agents.end(),
                                  [&](const auto& a) { return a.name == options.agent; });
  if (agent == setup.spec.agents.end()) {
    throw std::invalid_argument("agent: the run has no agent '" + options.agent + "'");
  }
  setup.children.push_back(*agent);
  setup.models.push_back(load_model_file(find_model_file(options.run_dir, options.agent)));
  setup.hand = body_name(setup.spec, options.hand);
  return setup;
}

Setup resolve(const HandTargetOptions& options) {
  Setup setup;
  setup.spec = read_run_spec(options.run_dir, options.robots_dir);
  if (!setup.spec.hierarchy) return resolve_flat(options, std::move(setup));
  if (!options.agent.empty()) {
    throw std::invalid_argument("agent: the run has a parent agent, which plans for its children");
  }
  const experiments::HierarchySpec& hierarchy = *setup.spec.hierarchy;
  setup.hand = options.hand.empty() ? hierarchy.hand : body_name(setup.spec, options.hand);
  if (setup.hand.empty()) {
    throw std::invalid_argument("hand: the run's hierarchy names no hand (hierarchy.hand)");
  }
  const std::string summary_path = options.run_dir + "/summary.json";
  const nlohmann::json summary = common::read_json_file(summary_path, "the run's summary");
  const nlohmann::json& parent_section =
      common::require(summary, "parent", nlohmann::json::value_t::object, summary_path);
  std::vector<agent::StateSpace> spaces;
  std::vector<std::vector<int>> interesting;
  for (const std::string& child : hierarchy.children) {
    const auto agent = std::find_if(setup.spec.agents.begin(), setup.spec.agents.end(),
                                    [&](const auto& a) { return a.name == child; });
    setup.children.push_back(*agent);  // the spec's reader checked that it exists
    setup.models.push_back(load_model_file(find_model_file(options.run_dir, child)));
    spaces.push_back(setup.models.back().space());
    interesting.push_back(interesting_of(parent_section, child, summary_path));
  }
  try {
    setup.parent = std::make_unique<agent::ParentModel>(spaces, interesting);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(summary_path + ": parent: " + e.what());
  }
  const experiments::RunDatabase database =
      experiments::RunDatabase::open_for_reading(options.run_dir);
  for (const experiments::TransitionRow& row : database.transitions(experiments::kParentAgent)) {
    try {
      setup.parent->observe(row.state, row.action, row.outcome);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(database.path() + ": parent transition " + std::to_string(row.n) +
                               ": " + e.what());
    }
    ++setup.parent_transitions;
  }
  return setup;
}

// The children's part maps on a rig.
std::vector<experiments::PartAgent> part_maps(const Setup& setup,
                                              const reactive::ReactiveController& controller) {
  std::vector<experiments::PartAgent> maps;
  for (size_t c = 0; c < setup.children.size(); ++c) {
    const experiments::AgentSpec& child = setup.children[c];
    maps.emplace_back(child.name, controller, child.part, child.learned_joints);
    maps.back().check_space(setup.models[c].space());
  }
  return maps;
}

std::vector<std::string> joint_names(const robot::Robot& robot) {
  std::vector<std::string> names;
  for (const auto& joint : robot.joints()) names.push_back(joint.name);
  return names;
}

// Every product state's hand position, the rest of the robot at `start_q_deg`.
std::vector<Point> product_hands(const Setup& setup, const reactive::ReactiveController& controller,
                                 const std::vector<experiments::PartAgent>& maps,
                                 HandKinematics& kinematics, std::span<const double> start_q_deg) {
  const agent::StateSpace& product = setup.space();
  std::vector<Point> hands(product.num_states());
  for (int x = 0; x < product.num_states(); ++x) {
    std::vector<double> q(start_q_deg.begin(), start_q_deg.end());
    const std::vector<int> states = setup.child_states(x);
    for (size_t c = 0; c < maps.size(); ++c) {
      const std::vector<double> part = maps[c].attractor_for(setup.models[c].space(), states[c]);
      const std::vector<int>& joints = controller.part_joints(maps[c].part());
      for (size_t j = 0; j < joints.size(); ++j) q[joints[j]] = part[j];
    }
    hands[x] = kinematics.position_m(q);
  }
  return hands;
}

// A rig at the world's starting pose with what a trial reads from it: the children's part
// maps, the hand's kinematics and every planner state's hand position there.
struct HandRig {
  experiments::Rig rig;
  std::vector<experiments::PartAgent> maps;
  std::unique_ptr<HandKinematics> kinematics;
  std::vector<Point> hands;
};

HandRig hand_rig(const Setup& setup, std::uint64_t seed) {
  HandRig made{experiments::make_rig(setup.spec.world, seed), {}, nullptr, {}};
  const reactive::ReactiveController& controller = *made.rig.controller;
  made.maps = part_maps(setup, controller);
  made.kinematics = std::make_unique<HandKinematics>(experiments::world_model(setup.spec.world),
                                                     setup.hand, joint_names(controller.robot()));
  made.hands =
      product_hands(setup, controller, made.maps, *made.kinematics, controller.positions_deg());
  return made;
}

std::vector<int> goal_set(const std::vector<Point>& hands, const Point& target, double tolerance) {
  std::vector<int> goals;
  for (size_t x = 0; x < hands.size(); ++x) {
    if (distance_m(hands[x], target) <= tolerance) goals.push_back(static_cast<int>(x));
  }
  return goals;
}

// Random targets: hand positions of the run's trajectory that some product state reaches
// within the tolerance, but none with the first child where it starts.
std::vector<Point> draw_targets(const HandTargetOptions& options, const Setup& setup,
                                const std::vector<Point>& hands, int first_child_start,
                                HandKinematics& kinematics) {
  const std::vector<experiments::PoseRow> poses =
      experiments::RunDatabase::open_for_reading(options.run_dir).trajectory();
  std::vector<Point> pool;
  const size_t stride = std::max<size_t>(1, poses.size() / 5000);
  for (size_t i = 0; i < poses.size(); i += stride) {
    const Point p = kinematics.position_m(poses[i].q_deg);
    bool near_some = false, near_start = false;
    for (size_t x = 0; x < hands.size() && !near_start; ++x) {
      if (distance_m(hands[x], p) > options.tolerance_m) continue;
      near_some = true;
      near_start = setup.child_states(static_cast<int>(x))[0] == first_child_start;
    }
    if (near_some && !near_start) pool.push_back(p);
  }
  if (pool.empty()) {
    throw std::runtime_error("no hand position of the run's trajectory needs '" +
                             setup.children[0].name + "' to move to come within " +
                             std::to_string(options.tolerance_m) + " m: no random target");
  }
  std::mt19937_64 rng(common::seed_stream(options.seed, "hand-targets"));
  std::vector<Point> targets;
  for (int t = 0; t < options.trials; ++t) targets.push_back(pool[rng() % pool.size()]);
  return targets;
}

// A child walks on its own model to `goal` as every trial plans a discrete step: the MDP
// planner, closed loop, failed steps set aside (planning::execute_trial_plan), until it
// is there or has taken `max_steps`. Returns its actions.
int walk_child(reactive::ReactiveController& controller, const experiments::PartAgent& map,
               const agent::TransitionModel& model, int goal, int max_steps) {
  const agent::StateSpace& space = model.space();
  planning::MdpPlanner planner(model);
  planner.plan(goal);
  const planning::Execution walked = planning::execute_trial_plan(
      planner, map.state_of_robot(space, controller.positions_deg()),
      [&](int state, int action) {
        const auto outcome =
            controller.run_action(map.part(), map.attractor_for(space, space.goal(state, action)));
        return map.state_of_part(space, outcome.final_deg);
      },
      max_steps);
  return static_cast<int>(walked.actions.size());
}

// The children alone, each with its own model and blind to the others': the first child
// (the torso) walks to its state from which some state of the others puts the hand nearest
// the target, and holds it; then each other child walks to its state that, with the ones
// before where they are, puts the hand nearest. max_actions is shared.
void children_alone(const HandTargetOptions& options, const Setup& setup, const Point& target,
                    int t, HandTargetRun& run) {
  HandRig made = hand_rig(setup, common::seed_stream(options.seed, "hand-trial", t));
  reactive::ReactiveController& controller = *made.rig.controller;
  const std::vector<experiments::PartAgent>& maps = made.maps;
  HandKinematics& kinematics = *made.kinematics;
  const std::vector<Point>& hands = made.hands;
  const double start_s = controller.robot().time_s();
  int left = options.max_actions;
  std::vector<int> fixed;  // the children's chosen states so far
  for (size_t c = 0; c < maps.size(); ++c) {
    // The nearest product state whose earlier children are where they were put.
    int best = -1;
    double nearest = 0.0;
    for (size_t x = 0; x < hands.size(); ++x) {
      const std::vector<int> states = setup.child_states(static_cast<int>(x));
      if (!std::equal(fixed.begin(), fixed.end(), states.begin())) continue;
      const double d = distance_m(hands[x], target);
      if (best < 0 || d < nearest) best = static_cast<int>(x), nearest = d;
    }
    const int goal = setup.child_states(best)[c];
    left -= walk_child(controller, maps[c], setup.models[c].model, goal, left);
    fixed.push_back(maps[c].state_of_robot(setup.models[c].space(), controller.positions_deg()));
  }
  run.alone_steps = options.max_actions - left;
  run.alone_robot_seconds = controller.robot().time_s() - start_s;
  run.alone_final_distance_m =
      distance_m(kinematics.position_m(controller.positions_deg()), target);
  run.alone_reached = run.alone_final_distance_m <= options.tolerance_m;
}

// The baseline that needs no learning: from the same start on a fresh rig, an
// inverse-kinematics solution for the target over the children's learned joints, set as
// one attractor of each child's part, all started together.
void direct_move(const HandTargetOptions& options, const Setup& setup, const Point& target, int t,
                 HandTargetRun& run) {
  HandRig made = hand_rig(setup, common::seed_stream(options.seed, "hand-trial", t));
  reactive::ReactiveController& controller = *made.rig.controller;
  const std::vector<experiments::PartAgent>& maps = made.maps;
  HandKinematics& kinematics = *made.kinematics;
  std::vector<int> joints;
  std::vector<double> lower, upper;
  for (const experiments::PartAgent& map : maps) {
    const std::vector<std::string>& names = map.learned_joints();
    const std::vector<double> low = map.learned_deg_of(std::vector<double>(names.size(), 0.0));
    const std::vector<double> high = map.learned_deg_of(std::vector<double>(names.size(), 1.0));
    for (size_t k = 0; k < names.size(); ++k) {
      joints.push_back(controller.robot().joint_index(names[k]));
      lower.push_back(low[k]);
      upper.push_back(high[k]);
    }
  }
  const std::vector<double> solution = solve_ik(kinematics, controller.positions_deg(), joints,
                                                lower, upper, target, run.ik_residual_m);
  const double start_s = controller.robot().time_s();
  for (const experiments::PartAgent& map : maps) {
    controller.start_action(map.part(), map.attractor_at(map.learned_deg(solution)));
  }
  const auto running = [&] {
    for (const experiments::PartAgent& map : maps) {
      if (controller.action_running(map.part())) return true;
    }
    return false;
  };
  while (running()) controller.tick();
  run.direct_robot_seconds = controller.robot().time_s() - start_s;
  run.direct_final_distance_m =
      distance_m(kinematics.position_m(controller.positions_deg()), target);
  run.direct_reached = run.direct_final_distance_m <= options.tolerance_m;
}

HandTargetRun run_trial(const HandTargetOptions& options, const Setup& setup,
                        const agent::TransitionModel& product, const Point& target, int t) {
  HandRig made = hand_rig(setup, common::seed_stream(options.seed, "hand-trial", t));
  reactive::ReactiveController& controller = *made.rig.controller;
  const std::vector<experiments::PartAgent>& maps = made.maps;
  HandKinematics& kinematics = *made.kinematics;
  const std::vector<Point>& hands = made.hands;
  HandTargetRun run;
  run.target_m = target;
  std::vector<int> states;
  for (size_t c = 0; c < maps.size(); ++c) {
    states.push_back(maps[c].state_of_robot(setup.models[c].space(), controller.positions_deg()));
  }
  int x = setup.state_of(states);
  run.start_state = x;
  const std::vector<int> goals = goal_set(hands, target, options.tolerance_m);
  run.goal_states = static_cast<int>(goals.size());
  const double robot_start = controller.robot().time_s();
  const auto in_goals = [&](int s) {
    return std::find(goals.begin(), goals.end(), s) != goals.end();
  };
  if (!goals.empty()) {
    agent::ValueIterationOptions vi;
    vi.goal_states = goals;
    const agent::ValueIterationResult values = agent::value_iteration(product, {}, vi);
    std::mt19937_64 ties(common::seed_stream(options.seed, "hand-trial-ties", t));
    while (!in_goals(x) && run.steps < options.max_actions) {
      const int a = agent::greedy_action(product.space(), values, x, ties);
      const agent::ParentModel::ChildAction move = setup.move_of(x, a);
      const agent::StateSpace& space = setup.models[move.child].space();
      const std::vector<int> now = setup.child_states(x);
      const auto outcome = controller.run_action(
          maps[move.child].part(),
          maps[move.child].attractor_for(space, space.goal(now[move.child], move.action)));
      std::vector<int> next = now;
      next[move.child] = maps[move.child].state_of_part(space, outcome.final_deg);
      x = setup.state_of(next);
      ++run.steps;
    }
    run.reached_goal_set = in_goals(x);
  }
  run.final_m = kinematics.position_m(controller.positions_deg());
  run.final_distance_m = distance_m(run.final_m, target);
  run.reached = run.final_distance_m <= options.tolerance_m;
  run.robot_seconds = controller.robot().time_s() - robot_start;
  direct_move(options, setup, target, t, run);
  children_alone(options, setup, target, t, run);
  run.failure = run.reached             ? ""
                : goals.empty()         ? "no state reaches it"
                : !run.reached_goal_set ? "step limit"
                                        : "ended off target";
  return run;
}

}  // namespace

std::vector<std::array<double, 3>> parse_hand_targets(const std::string& text) {
  if (text == "random") return {};
  if (!text.empty() && text[0] == '@') {
    const std::string path = text.substr(1);
    const nlohmann::json result = common::read_json_file(path, "targets (an earlier result)");
    const nlohmann::json& runs =
        common::require(result, "runs", nlohmann::json::value_t::array, path);
    std::vector<Point> targets;
    for (const nlohmann::json& run : runs) {
      const nlohmann::json& t =
          common::require(run, "target_m", nlohmann::json::value_t::array, path, "runs: ");
      if (t.size() != 3 || !t[0].is_number() || !t[1].is_number() || !t[2].is_number()) {
        throw std::invalid_argument("target_m: " + path + ": a run's target_m is not x, y, z");
      }
      targets.push_back({t[0].get<double>(), t[1].get<double>(), t[2].get<double>()});
    }
    if (targets.empty()) throw std::invalid_argument("target_m: " + path + " holds no runs");
    return targets;
  }
  std::string spaced = text;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  std::istringstream in(spaced);
  std::vector<double> values;
  std::string field;
  while (in >> field) {
    const std::optional<double> value = common::parse_number(field);
    if (!value) {
      throw std::invalid_argument("target_m: '" + field + "' is not a position in metres");
    }
    values.push_back(*value);
  }
  if (values.size() != 3) {
    throw std::invalid_argument(
        "target_m must be 'random', @FILE or three numbers x,y,z in metres (got " +
        std::to_string(values.size()) + ")");
  }
  return {Point{values[0], values[1], values[2]}};
}

HandTargetResult run_hand_target_trials(const HandTargetOptions& options) {
  if (options.trials < 1) throw std::invalid_argument("trials must be a whole number >= 1");
  if (!(options.tolerance_m > 0.0 && options.tolerance_m <= 1.0)) {
    throw std::invalid_argument("tolerance_m must be within (0, 1] metres");
  }
  if (options.max_actions < 1) throw std::invalid_argument("max_actions must be >= 1");
  const Setup setup = resolve(options);
  std::vector<const agent::TransitionModel*> children;
  for (const agent::LoadedModel& loaded : setup.models) children.push_back(&loaded.model);
  const agent::TransitionModel product =
      setup.parent ? setup.parent->product_model(children) : setup.models[0].model;

  std::vector<Point> targets;
  if (options.targets_m.size() == 1) {
    targets.assign(options.trials, options.targets_m[0]);
  } else if (!options.targets_m.empty()) {
    if (static_cast<int>(options.targets_m.size()) != options.trials) {
      throw std::invalid_argument("trials: " + std::to_string(options.trials) + " for " +
                                  std::to_string(options.targets_m.size()) + " targets");
    }
    targets = options.targets_m;
  } else {
    HandRig made = hand_rig(setup, options.seed);
    const int first_start =
        made.maps[0].state_of_robot(setup.models[0].space(), made.rig.controller->positions_deg());
    targets = draw_targets(options, setup, made.hands, first_start, *made.kinematics);
  }
  HandTargetResult result;
  result.hand = setup.hand;
  result.seed = options.seed;
  result.tolerance_m = options.tolerance_m;
  result.planner = setup.parent ? "parent" : "flat";
  result.product_states = setup.space().num_states();
  result.parent_transitions = setup.parent_transitions;
  double robot_s = 0.0;
  for (int t = 0; t < options.trials; ++t) {
    result.runs.push_back(run_trial(options, setup, product, targets[t], t));
    result.reached += result.runs.back().reached ? 1 : 0;
    result.direct_reached += result.runs.back().direct_reached ? 1 : 0;
    result.alone_reached += result.runs.back().alone_reached ? 1 : 0;
    robot_s += result.runs.back().robot_seconds;
  }
  result.trials = options.trials;
  result.mean_robot_seconds = robot_s / options.trials;
  return result;
}

nlohmann::json to_json(const HandTargetResult& result) {
  nlohmann::json runs = nlohmann::json::array();
  for (const HandTargetRun& run : result.runs) {
    runs.push_back({{"target_m", run.target_m},
                    {"final_m", run.final_m},
                    {"start_state", run.start_state},
                    {"goal_states", run.goal_states},
                    {"reached_goal_set", run.reached_goal_set},
                    {"steps", run.steps},
                    {"final_distance_m", run.final_distance_m},
                    {"reached", run.reached},
                    {"robot_seconds", run.robot_seconds},
                    {"failure", run.failure},
                    {"direct_final_distance_m", run.direct_final_distance_m},
                    {"direct_reached", run.direct_reached},
                    {"direct_robot_seconds", run.direct_robot_seconds},
                    {"ik_residual_m", run.ik_residual_m},
                    {"alone_final_distance_m", run.alone_final_distance_m},
                    {"alone_reached", run.alone_reached},
                    {"alone_steps", run.alone_steps},
                    {"alone_robot_seconds", run.alone_robot_seconds}});
  }
  return {{"planner", result.planner},
          {"hand", result.hand},
          {"seed", result.seed},
          {"tolerance_m", result.tolerance_m},
          {"product_states", result.product_states},
          {"parent_transitions", result.parent_transitions},
          {"trials", result.trials},
          {"reached", result.reached},
          {"reached_rate", static_cast<double>(result.reached) / result.trials},
          {"mean_robot_seconds", result.mean_robot_seconds},
          {"direct_reached", result.direct_reached},
          {"alone_reached", result.alone_reached},
          {"runs", runs}};
}

}  // namespace curious::evaluation
