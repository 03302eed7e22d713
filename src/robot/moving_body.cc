#include "robot/moving_body.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace curious::robot {

void check_moving_body(const MovingBodySpec& spec) {
  const std::string who = "moving body '" + spec.body + "'";
  if (spec.body.empty()) throw std::invalid_argument("a moving body needs the name of its body");
  if (spec.places_m.size() < 2) throw std::invalid_argument(who + " needs at least two places");
  for (size_t i = 0; i < spec.places_m.size(); ++i) {
    for (double x : spec.places_m[i]) {
      if (!std::isfinite(x)) {
        throw std::invalid_argument(who + ": place " + std::to_string(i) + " is not finite");
      }
    }
    for (size_t j = 0; j < i; ++j) {
      if (spec.places_m[i] == spec.places_m[j]) {
        throw std::invalid_argument(who + ": places " + std::to_string(j) + " and " +
                                    std::to_string(i) + " are the same");
      }
    }
  }
  if (!(spec.mean_dwell_s > 0.0) || !std::isfinite(spec.mean_dwell_s)) {
    throw std::invalid_argument(who + ": mean_dwell_s must be finite and > 0");
  }
  if (!(spec.speed_m_s > 0.0) || !std::isfinite(spec.speed_m_s)) {
    throw std::invalid_argument(who + ": speed_m_s must be finite and > 0");
  }
}

MovingBodyMotion::MovingBodyMotion(MovingBodySpec spec, std::uint64_t seed)
    : spec_(std::move(spec)), rng_(seed) {
  check_moving_body(spec_);
  position_ = spec_.places_m[0];
  wait_left_s_ = draw_dwell();
}

void MovingBodyMotion::reset(std::uint64_t seed) {
  rng_.seed(seed);
  target_ = static_cast<int>(rng_() % spec_.places_m.size());
  position_ = spec_.places_m[static_cast<size_t>(target_)];
  travelling_ = false;
  wait_left_s_ = draw_dwell();
}

double MovingBodyMotion::draw_dwell() {
  // From the generator's bits, not std::exponential_distribution, whose algorithm the
  // standard leaves to the library: a run's box moves the same wherever it is rebuilt.
  const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;  // [0, 1)
  return -spec_.mean_dwell_s * std::log1p(-u);
}

const std::array<double, 3>& MovingBodyMotion::step(double dt) {
  if (!travelling_) {
    wait_left_s_ -= dt;
    if (wait_left_s_ > 0.0) return position_;
    const int others = static_cast<int>(spec_.places_m.size()) - 1;
    const int pick = static_cast<int>(rng_() % static_cast<std::uint64_t>(others));
    target_ = pick >= target_ ? pick + 1 : pick;
    travelling_ = true;
  }
  const auto& goal = spec_.places_m[static_cast<size_t>(target_)];
  double gap[3], length = 0.0;
  for (int i = 0; i < 3; ++i) {
    gap[i] = goal[i] - position_[i];
    length += gap[i] * gap[i];
  }
  length = std::sqrt(length);
  const double travel = spec_.speed_m_s * dt;
  if (length <= travel) {
    position_ = goal;
    travelling_ = false;
    wait_left_s_ = draw_dwell();
  } else {
    for (int i = 0; i < 3; ++i) position_[i] += gap[i] * travel / length;
  }
  return position_;
}

void MovingBodyMotion::save_state(common::StateWriter& out) const {
  out.tag("moving_body");
  out.put(spec_.body);
  for (double x : position_) out.put(x);
  out.put<int>(target_);
  out.put<int>(travelling_ ? 1 : 0);
  out.put(wait_left_s_);
  std::ostringstream generator;
  generator << rng_;
  out.put(generator.str());
}

void MovingBodyMotion::restore_state(common::StateReader& in) {
  in.expect("moving_body");
  if (in.get_string() != spec_.body) {
    throw common::StateError("checkpoint of another moving body than '" + spec_.body + "'");
  }
  for (double& x : position_) x = in.get<double>();
  target_ = in.get<int>();
  travelling_ = in.get<int>() == 1;
  wait_left_s_ = in.get<double>();
  if (target_ < 0 || target_ >= static_cast<int>(spec_.places_m.size())) {
    throw common::StateError("checkpoint's moving body '" + spec_.body + "' has no place " +
                             std::to_string(target_));
  }
  std::istringstream generator(in.get_string());
  generator >> rng_;
  if (!generator) throw common::StateError("checkpoint's moving-body generator is unreadable");
}

}  // namespace curious::robot
