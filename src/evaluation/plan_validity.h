// The PRM's validity check on the iCub: is a configuration of one body part's learned
// joints, with every other joint held, free of collisions and inside the reactive layer's
// hard rules? It asks the same things the reactive layer enforces, on its own copy of the
// layer's geometric model (so the controller's own model is never disturbed):
//   - no body of the part intersects another body (robot or obstacle): every envelope
//     contact that involves the part has distance_m >= clearance_m. The envelope contacts
//     reach out to the envelope margin, so only their sign matters with clearance 0;
//   - every learned joint inside the robot's range (held joints are where they are);
//   - every enforced linear rule's margin >= 0 (ReactiveController::constraint_margins on
//     the whole robot configuration).
// The joints the check does not vary are held in one of two worlds (docs/design-notes.md,
// "The geometric baselines' vanishing goals"):
//   - at rest: where they were when the check was made (the trials' first moment, nothing
//     pushing them); the world the roadmap is built in and the fair goals are chosen in;
//   - as measured now (set_measured): the reactive layer's fields move every joint that
//     closes a gap, whoever owns it, so an arm resting against the shelf leans the torso
//     away (up to 15 degrees at a trial's start) for as long as it stays near the shelf.
// A configuration passes when it passes as measured, or, inside the query's goal region (a
// goal state's region: where the arm counts as arrived), at rest: a goal chosen valid stays
// valid at every query, and so does the way into it, the arm having left the place that
// leaned the torso when it gets there. Elsewhere the measured world alone: a path judged at
// rest near a leaning arm runs into the shelf the lean keeps it from, and the PRM asked
// again from where that step was blocked gives the same step until the step limit.
// Units: joint angles in degrees, lengths in metres.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "agent/state_space.h"
#include "planning/prm_planner.h"
#include "reactive/controller.h"
#include "reactive/geometric_model.h"
#include "robot/mjcf.h"

namespace curious::evaluation {

class PartValidity final : public planning::ConfigurationValidity {
 public:
  // Whether a configuration of the learned joints (degrees, the box's order) lies in the
  // query's goal region.
  using GoalRegion = std::function<bool(std::span<const double>)>;

  // `model`: the world model the controller's geometric model loads. `learned_joints`: robot
  // joint indices, one per dimension of the planner's box, in its order. `rest_deg`: the
  // whole robot configuration (robot order) the other joints are held at at rest; the
  // measured world starts equal to it. `clearance_m` must
  // be in [0, envelope margin): contacts farther than the envelope are not reported.
  // The controller must outlive this object. Throws std::invalid_argument for bad
  // arguments, std::runtime_error when the model cannot be loaded.
  PartValidity(const robot::MjcfSource& model, const reactive::ReactiveController& controller,
               int part, std::vector<int> learned_joints, std::span<const double> rest_deg,
               double clearance_m = 0.0);
  ~PartValidity() override;

  // Valid as measured, or at rest inside the goal region (see the top of this file).
  bool is_valid(std::span<const double> q_deg) const override;
  // Why `q_deg` is invalid, or "" when it is valid: "range <joint>", "rule <name>",
  // "contact <body1>|<body2>"; inside the goal region the rest world's reason, else the
  // measured world's.
  std::string why_invalid(std::span<const double> q_deg) const;
  // The reason in one world alone: the other joints at `held_deg` (robot order, whole
  // configuration), moving bodies where set_moving_bodies put them.
  std::string why_invalid_held(std::span<const double> q_deg,
                               std::span<const double> held_deg) const;

  // The measured world: the whole configuration as the encoders read it now (robot order;
  // its learned joints are ignored). `goal_region` (the learned joints, the box's order)
  // says where the rest world holds as well; empty: nowhere. Throws std::invalid_argument
  // for a configuration of the wrong size.
  void set_measured(std::span<const double> measured_deg, GoalRegion goal_region);
  std::span<const double> rest() const { return rest_deg_; }
  // Puts the world's moving bodies where `obstacles` says (robot::Robot::moving_obstacles):
  // the check is of a snapshot of the world, as a roadmap is built in one. Throws
  // std::invalid_argument for a body the model has not as a moving one.
  void set_moving_bodies(std::span<const robot::ObstaclePosition> obstacles);

 private:
  // The whole configuration with the learned joints at q_deg, the others at held_deg, in q_.
  void fill(std::span<const double> q_deg, std::span<const double> held_deg) const;
  // Refuses a whole configuration of the wrong size, naming `what`.
  void check_size(std::span<const double> whole_deg, const char* what) const;

  const reactive::ReactiveController& controller_;
  std::unique_ptr<reactive::GeometricModel> geometry_;  // set_positions in a const check
  std::vector<int> learned_;
  std::vector<double> rest_deg_;
  std::vector<double> measured_deg_;
  GoalRegion goal_region_;  // empty: no query yet, or no goal region
  double clearance_m_;
  std::vector<char> part_body_;  // per geometric-model body: moves with the part's joints
  mutable std::vector<double> q_;
};

// Fair goals (issue 13): a goal state whose sample the validity check refuses (a cable
// rule broken, the hand in the table) is replaced, for every planner alike, by the nearest
// configuration inside the state's Voronoi region that it accepts. The search, in the
// state space's normalised coordinates (each joint's range scaled to [0, 1], the metric
// the regions are drawn in):
//   - the sample itself, if valid;
//   - else shells of radius r = 0.005, 0.010, ... up to 0.5 around the sample, each tried
//     along a fixed set of directions: the 3^n - 1 lattice directions ({-1, 0, 1}^n,
//     normalised) and 64 more drawn uniformly on the sphere from a fixed seed;
//   - a point counts when it lies inside [0, 1]^n, in the state's region (its nearest
//     sample is the state's, ties as StateSpace::nearest_state breaks them) and is valid.
// The first shell with such a point gives the answer, its first direction in that order.
// It is approximate: the nearest among the points searched, within one shell (0.005 of
// each joint's range, under a degree on the iCub's arm) of the nearest along those
// directions; in 4-D, 144 directions leave wide gaps between them, so a nearer valid point
// off them can exist.
struct GoalConfiguration {
  std::vector<double> q_deg;  // the learned joints, degrees, the bounds' order
  bool projected = false;     // false: the sample itself
  double distance = 0.0;      // from the sample, normalised units
};

// std::nullopt when no point of the region passes. `bounds` maps normalised coordinates to
// degrees, one per dimension of `space`.
std::optional<GoalConfiguration> nearest_valid_in_region(
    const agent::StateSpace& space, int state, const std::vector<planning::JointInterval>& bounds,
    const planning::ConfigurationValidity& validity);

}  // namespace curious::evaluation
