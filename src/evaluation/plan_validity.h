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
// Units: joint angles in degrees, lengths in metres.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "planning/prm_planner.h"
#include "reactive/controller.h"
#include "reactive/geometric_model.h"
#include "robot/mjcf.h"

namespace curious::evaluation {

class PartValidity final : public planning::ConfigurationValidity {
 public:
  // `model`: the world model the controller's geometric model loads. `learned_joints`: robot
  // joint indices, one per dimension of the planner's box, in its order. `held_deg`: the
  // whole robot configuration (robot order) the other joints are held at. `clearance_m` must
  // be in [0, envelope margin): contacts farther than the envelope are not reported.
  // The controller must outlive this object. Throws std::invalid_argument for bad
  // arguments, std::runtime_error when the model cannot be loaded.
  PartValidity(const robot::MjcfSource& model, const reactive::ReactiveController& controller,
               int part, std::vector<int> learned_joints, std::span<const double> held_deg,
               double clearance_m = 0.0);
  ~PartValidity() override;

  bool is_valid(std::span<const double> q_deg) const override;
  // Why `q_deg` is invalid, or "" when it is valid: "range <joint>", "rule <name>",
  // "contact <body1>|<body2>".
  std::string why_invalid(std::span<const double> q_deg) const;

  // Changes where the other joints are held (robot order, whole configuration).
  void set_held(std::span<const double> held_deg);
  std::span<const double> held() const { return held_deg_; }

 private:
  // The whole configuration with the learned joints at q_deg, in q_.
  void fill(std::span<const double> q_deg) const;

  const reactive::ReactiveController& controller_;
  std::unique_ptr<reactive::GeometricModel> geometry_;  // set_positions in a const check
  std::vector<int> learned_;
  std::vector<double> held_deg_;
  double clearance_m_;
  std::vector<char> part_body_;  // per geometric-model body: moves with the part's joints
  mutable std::vector<double> q_;
};

}  // namespace curious::evaluation
