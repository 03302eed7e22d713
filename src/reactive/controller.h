// The reactive controller: the paper's MoBeE (section 2.1, Figures 1-2).
//
// Inputs: the robot's encoders (through the Robot interface) and one attractor q* per
// body part. Output: joint velocity commands streamed to the robot at a fixed rate.
// Each tick integrates, per joint (M = mass, C = damping, degrees):
//     M a = -C v + f_attractor(q* - q) + f_joint_limits(q) + f_constraints(q) + f_fields(q)
//     v  <- v + a dt,   command v
// An action sets one part's attractor and ends when that part settles (|a| and |v| below
// thresholds) or times out. Parts run actions independently, in the same loop.
// It knows nothing of learning agents; it sees the robot only through Robot.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "reactive/geometric_model.h"
#include "reactive/reactive_config.h"
#include "robot/robot.h"

namespace curious::reactive {

// The version of what this layer does to a robot's motion, recorded in every run's dynamics
// fingerprint (docs/run-format.md): a resume refuses a run begun under another. Bump it with
// any change that can move a joint differently for the same encoders and attractors (the
// integration, a field's law, a limit's band, the settle or blocked tests, a default of
// ReactiveConfig), never for refactoring, logging or speed alone.
// 2: the approach-speed bound (ReactiveConfig::field_approach_time_s) and the stall ending
// (ReactiveConfig::stall_time_s).
// 3: box-box distances, normals and points computed by robot/box_contact.h, not MuJoCo's.
inline constexpr int kReactiveLayerVersion = 3;

// How an action ended. kBlocked: the part met the settle thresholds while something pushed
// it back (a field, a rule's or a joint limit's band), or stalled (its encoders stood still
// for ReactiveConfig::stall_time_s), with some joint farther than
// ReactiveConfig::blocked_distance_deg from its attractor: it rests against an obstacle or
// a rule. kSettled: it came to rest otherwise, at or near its attractor. kTimedOut: it
// did neither within the timeout.
enum class ActionEnd { kSettled, kBlocked, kTimedOut };
// "settled", "blocked" or "timeout": how records and Python name an ending.
const char* action_end_name(ActionEnd end);
// The ending a record names; nullopt for a name that is none of them.
std::optional<ActionEnd> action_end_from_name(const std::string& name);

// What one action did.
struct ActionOutcome {
  int part = -1;
  ActionEnd end = ActionEnd::kSettled;
  std::vector<double> attractor_deg;  // the part's q*, its joints' order
  std::vector<double> final_deg;      // encoders of the part's joints at the end
  double started_s = 0.0;             // robot time
  double duration_s = 0.0;
  // What pushed back on the way: joint names whose limit band was entered, constraint
  // names whose band was entered, and "body1|body2" pairs whose envelopes overlapped.
  std::set<std::string> joint_limits;
  std::set<std::string> constraints;
  std::set<std::string> fields;
};

// The forces of the last tick, per joint (the robot's joint order), for inspection.
struct ForceTerms {
  std::vector<double> attractor, joint_limits, constraints, fields, total;
};

class ReactiveController {
 public:
  // Checks the configuration against the robot: every part's joint must exist, every
  // constraint's joints too. Throws std::invalid_argument / std::runtime_error with one
  // line. The attractors start at the robot's current positions, so nothing moves.
  ReactiveController(robot::Robot& robot, const ReactiveConfig& config);

  const ReactiveConfig& config() const { return config_; }
  int part_count() const { return static_cast<int>(parts_.size()); }
  const std::string& part_name(int part) const;
  // Throws std::invalid_argument naming the part and listing the known ones.
  int part_index(const std::string& name) const;
  // Robot joint indices of a part's joints.
  const std::vector<int>& part_joints(int part) const;

  // Sets a part's attractor (degrees, one per joint of the part) and starts an action.
  // Refuses non-finite values and wrong sizes (std::invalid_argument); then nothing
  // changes. Values beyond the joint ranges are allowed: the fields keep the robot safe.
  void start_action(int part, std::span<const double> attractor_deg);
  bool action_running(int part) const;
  // Ends the part's action, if any, without an outcome, and sets its attractor where its
  // encoders are now, so it stays still there (the fields still act on it). For a learner
  // that has finished while others go on.
  void hold_part(int part);

  // One control period: read encoders, compute forces, command velocities, let the
  // robot advance by 1 / control_rate_hz. Returns the actions that ended in this tick.
  std::vector<ActionOutcome> tick();

  // Runs ticks until the part's action ends; other parts keep moving meanwhile (their
  // outcomes, if they end too, are appended to `others` when given).
  ActionOutcome run_action(int part, std::span<const double> attractor_deg,
                           std::vector<ActionOutcome>* others = nullptr);

  // Latest encoder readings (degrees, robot order) and the latest force terms.
  std::span<const double> positions_deg() const { return q_; }
  std::span<const double> velocities_deg_s() const { return v_; }
  std::span<const double> accelerations_deg_s2() const { return a_; }
  const ForceTerms& forces() const { return forces_; }
  const GeometricModel& geometric_model() const { return *geometry_; }
  double period_s() const { return 1.0 / config_.control_rate_hz; }
  robot::Robot& robot() { return robot_; }
  const robot::Robot& robot() const { return robot_; }

  // Checkpoints: the integrated velocities (and the last readings and accelerations, for
  // inspection), every part's attractor and its action under way with what pushed it so
  // far, and the held joints' attractors. Everything else is recomputed each tick.
  void save_state(common::StateWriter& out) const;
  // Throws common::StateError for a checkpoint of another configuration.
  void restore_state(common::StateReader& in);

  // The margin of every enforced rule at q: its value a.q + b in degrees (negative when
  // broken; joint-space distance to the boundary is that over |a|). A conditional rule's
  // margin combines its own and its condition's (degrees until it switches on).
  std::vector<double> constraint_margins(std::span<const double> q_deg) const;
  const std::vector<std::string>& constraint_names() const { return constraint_names_; }

 private:
  struct Part {
    std::string name;
    std::vector<int> joints;
    std::vector<double> attractor_deg;
    bool running = false;
    bool pushed = false;  // a field, a rule's or a limit's band acts on it this tick
    ActionOutcome outcome;
    // The stall test's window: where the encoders read when it began (the part's joints'
    // order), and when (robot time).
    std::vector<double> stall_anchor_deg;
    double stall_anchor_s = 0.0;
  };
  struct Rule {
    std::vector<std::pair<int, double>> coefficients;  // robot joint index, coefficient
    double offset = 0.0;
    double norm = 1.0;
    int active_above_joint = -1;
    double active_above_deg = 0.0;
  };

  struct RuleMargin {
    double margin;            // degrees to the boundary, negative when broken
    double rule_weight;       // how much of the push goes along the rule's normal
    double condition_weight;  // and how much switches the condition off
  };
  RuleMargin rule_margin(const Rule& rule, std::span<const double> q) const;
  void compute_forces();
  void sum_forces();  // forces_.total from the terms
  void keep_fields_off_hard_limits();
  // Adds to forces_.fields the springs' response when their stiffness and damping are
  // taken at the end of the step (implicitly) rather than at its start.
  void integrate_fields_implicitly(double dt);
  // Scales v_ down on the joints of each field whose gap it would close faster than the
  // approach bound allows (ReactiveConfig::field_approach_time_s).
  void bound_approach_speeds();
  // Whether the part's encoders have stood still for the stall window; moves the window on
  // when a joint left it.
  bool stalled(Part& part, double now_s);
  void start_stall_window(Part& part, double now_s);

  robot::Robot& robot_;
  ReactiveConfig config_;
  std::unique_ptr<GeometricModel> geometry_;
  // The geometric model's mocap index of each of the robot's moving obstacles, in its order.
  std::vector<int> obstacle_mocap_;
  // Puts the robot's moving obstacles where its perception reports them.
  void sync_moving_obstacles();
  std::vector<Part> parts_;
  std::vector<int> part_of_joint_;  // -1 for joints no part owns (held where they are)
  std::vector<double> hold_deg_;    // attractor of joints no part owns
  std::vector<Rule> rules_;
  std::vector<std::string> constraint_names_;
  std::vector<RuleMargin> rule_margins_;  // of the current tick, one per rule
  std::vector<double> q_, v_, a_;
  ForceTerms forces_;
  // Per tick, recomputed: the field springs (owned by geometry_), the step's velocities
  // before the clamp, and the implicit step's matrix.
  std::span<const GeometricModel::FieldSpring> springs_;
  std::vector<double> v_next_, matrix_;
};

}  // namespace curious::reactive
