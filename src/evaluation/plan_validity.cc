#include "evaluation/plan_validity.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace curious::evaluation {

PartValidity::PartValidity(const robot::MjcfSource& model,
                           const reactive::ReactiveController& controller, int part,
                           std::vector<int> learned_joints, std::span<const double> rest_deg,
                           double clearance_m)
    : controller_(controller), learned_(std::move(learned_joints)), clearance_m_(clearance_m) {
  const auto& specs = controller_.robot().joints();
  const double envelope = controller_.config().envelope_margin_m;
  if (!(clearance_m_ >= 0.0 && clearance_m_ < envelope)) {
    throw std::invalid_argument("PRM clearance must be in [0, " + std::to_string(envelope) +
                                ") m (the envelope margin), not " + std::to_string(clearance_m_));
  }
  if (learned_.empty()) throw std::invalid_argument("PartValidity: no learned joints");
  for (int joint : learned_) {
    if (joint < 0 || joint >= static_cast<int>(specs.size())) {
      throw std::invalid_argument("PartValidity: joint index " + std::to_string(joint) +
                                  " out of range");
    }
  }
  std::vector<std::string> names;
  for (const auto& spec : specs) names.push_back(spec.name);
  geometry_ = std::make_unique<reactive::GeometricModel>(model, names, envelope);
  check_size(rest_deg, "rest configuration");
  rest_deg_.assign(rest_deg.begin(), rest_deg.end());
  measured_deg_ = rest_deg_;

  // A body moves with the part when a joint of the part lies on its chain to the root;
  // MuJoCo numbers bodies so that a parent comes before its children.
  const mjModel* m = geometry_->model();
  part_body_.assign(static_cast<size_t>(m->nbody), 0);
  for (int joint : controller_.part_joints(part)) {
    const int id = mj_name2id(m, mjOBJ_JOINT, specs[joint].name.c_str());
    part_body_[static_cast<size_t>(m->jnt_bodyid[id])] = 1;
  }
  for (int b = 1; b < m->nbody; ++b) {
    if (part_body_[static_cast<size_t>(m->body_parentid[b])]) part_body_[b] = 1;
  }
}

PartValidity::~PartValidity() = default;

void PartValidity::check_size(std::span<const double> whole_deg, const char* what) const {
  if (whole_deg.size() != controller_.robot().joints().size()) {
    throw std::invalid_argument("PartValidity: " + std::string(what) + " needs " +
                                std::to_string(controller_.robot().joints().size()) +
                                " angles, got " + std::to_string(whole_deg.size()));
  }
}

void PartValidity::set_measured(std::span<const double> measured_deg, GoalRegion goal_region) {
  check_size(measured_deg, "measured configuration");
  measured_deg_.assign(measured_deg.begin(), measured_deg.end());
  goal_region_ = std::move(goal_region);
}

void PartValidity::fill(std::span<const double> q_deg, std::span<const double> held_deg) const {
  if (q_deg.size() != learned_.size()) {
    throw std::invalid_argument("PartValidity: expected " + std::to_string(learned_.size()) +
                                " angles, got " + std::to_string(q_deg.size()));
  }
  q_.assign(held_deg.begin(), held_deg.end());
  for (size_t i = 0; i < learned_.size(); ++i) q_[static_cast<size_t>(learned_[i])] = q_deg[i];
}

bool PartValidity::is_valid(std::span<const double> q_deg) const {
  return why_invalid(q_deg).empty();
}

std::string PartValidity::why_invalid(std::span<const double> q_deg) const {
  // One world when they agree: before any query (the roadmap, the fair goals).
  if (measured_deg_ == rest_deg_) return why_invalid_held(q_deg, rest_deg_);
  std::string measured = why_invalid_held(q_deg, measured_deg_);
  if (measured.empty() || !goal_region_ || !goal_region_(q_deg)) return measured;
  return why_invalid_held(q_deg, rest_deg_);
}

std::string PartValidity::why_invalid_held(std::span<const double> q_deg,
                                           std::span<const double> held_deg) const {
  check_size(held_deg, "held configuration");
  fill(q_deg, held_deg);
  const auto& specs = controller_.robot().joints();
  // Only the learned joints: a held joint may sit a noisy encoder reading past its limit
  // (the left elbow starts at 15 degrees, its lower limit), and no plan can move it.
  for (int j : learned_) {
    const double q = q_[static_cast<size_t>(j)];
    if (!(q >= specs[j].lower_deg && q <= specs[j].upper_deg)) return "range " + specs[j].name;
  }
  const auto margins = controller_.constraint_margins(q_);
  for (size_t r = 0; r < margins.size(); ++r) {
    if (margins[r] < 0.0) return "rule " + controller_.constraint_names()[r];
  }
  geometry_->set_positions(q_);
  for (const reactive::FieldContact& c : geometry_->field_contacts()) {
    if (!part_body_[static_cast<size_t>(c.body1)] && !part_body_[static_cast<size_t>(c.body2)]) {
      continue;
    }
    if (c.distance_m < clearance_m_) {
      return "contact " + geometry_->body_name(c.body1) + "|" + geometry_->body_name(c.body2);
    }
  }
  return "";
}

void PartValidity::set_moving_bodies(std::span<const robot::ObstaclePosition> obstacles) {
  for (const robot::ObstaclePosition& obstacle : obstacles) {
    const int mocap = geometry_->moving_body(obstacle.body);
    if (mocap < 0) {
      throw std::invalid_argument("validity check: the model has no moving body '" + obstacle.body +
                                  "'");
    }
    geometry_->set_moving_body_position(mocap, obstacle.position_m);
  }
}

namespace {

// The search's directions: the lattice ones in lexicographic order, then the drawn ones.
std::vector<std::vector<double>> search_directions(int dims) {
  std::vector<std::vector<double>> directions;
  int combos = 1;
  for (int d = 0; d < dims; ++d) combos *= 3;
  for (int c = 0; c < combos; ++c) {
    std::vector<double> u(static_cast<size_t>(dims));
    double norm = 0.0;
    for (int d = 0, rest = c; d < dims; ++d, rest /= 3) {
      u[static_cast<size_t>(dims - 1 - d)] = rest % 3 - 1.0;
    }
    for (double x : u) norm += x * x;
    if (norm == 0.0) continue;
    for (double& x : u) x /= std::sqrt(norm);
    directions.push_back(std::move(u));
  }
  // Uniform on the sphere by rejection from the cube, from the generator's bits (the
  // standard's distributions differ between libraries).
  std::mt19937_64 rng(0x60A15);
  for (int drawn = 0; drawn < 64;) {
    std::vector<double> u(static_cast<size_t>(dims));
    double norm = 0.0;
    for (double& x : u) {
      x = 2.0 * (static_cast<double>(rng() >> 11) * 0x1.0p-53) - 1.0;
      norm += x * x;
    }
    if (norm > 1.0 || norm < 1e-6) continue;
    for (double& x : u) x /= std::sqrt(norm);
    directions.push_back(std::move(u));
    ++drawn;
  }
  return directions;
}

}  // namespace

std::optional<GoalConfiguration> nearest_valid_in_region(
    const agent::StateSpace& space, int state, const std::vector<planning::JointInterval>& bounds,
    const planning::ConfigurationValidity& validity) {
  const int dims = space.dims();
  if (static_cast<int>(bounds.size()) != dims) {
    throw std::invalid_argument("nearest_valid_in_region: " + std::to_string(bounds.size()) +
                                " joint ranges for a " + std::to_string(dims) + "-D state space");
  }
  if (state < 0 || state >= space.num_states()) {
    throw std::invalid_argument("nearest_valid_in_region: no state " + std::to_string(state));
  }
  const auto sample = space.sample(state);
  std::vector<double> x(sample.begin(), sample.end()), q(static_cast<size_t>(dims));
  auto to_deg = [&] {
    for (int d = 0; d < dims; ++d) {
      q[d] = bounds[d].low_deg + x[d] * (bounds[d].high_deg - bounds[d].low_deg);
    }
  };
  to_deg();
  if (validity.is_valid(q)) return GoalConfiguration{q, false, 0.0};
  const std::vector<std::vector<double>> directions = search_directions(dims);
  constexpr double kShell = 0.005;
  for (int shell = 1; shell <= 100; ++shell) {
    const double r = shell * kShell;
    for (const auto& u : directions) {
      bool inside = true;
      for (int d = 0; d < dims; ++d) {
        x[d] = sample[d] + r * u[d];
        inside = inside && x[d] >= 0.0 && x[d] <= 1.0;
      }
      if (!inside || space.nearest_state(x) != state) continue;
      to_deg();
      if (validity.is_valid(q)) return GoalConfiguration{q, true, r};
    }
  }
  return std::nullopt;
}

}  // namespace curious::evaluation
