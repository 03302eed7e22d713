// Reference forward kinematics of the iCub arms (iKin convention), written from the DH
// tables of the shared facts sheet. The model test checks the generated MJCF against it,
// so it deliberately shares no code with tools/gen_icub_model.py.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>

namespace curious::test {

struct DhLink {
  double a;          // metres
  double d;          // metres
  double alpha_deg;  // degrees
  double offset_deg;
};

// Standard DH: A = Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = q + offset.
inline Eigen::Matrix4d dh_transform(const DhLink& link, double q_rad) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double theta = q_rad + link.offset_deg * kDeg;
  const double alpha = link.alpha_deg * kDeg;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d a;
  a << ct, -st * ca, st * sa, link.a * ct,  //
      st, ct * ca, -ct * sa, link.a * st,   //
      0.0, sa, ca, link.d,                  //
      0.0, 0.0, 0.0, 1.0;
  return a;
}

// H0 of the iKin arm and torso chains.
inline Eigen::Matrix4d dh_base() {
  Eigen::Matrix4d h0;
  h0 << 0, -1, 0, 0,  //
      0, 0, -1, 0,    //
      1, 0, 0, 0,     //
      0, 0, 0, 1;
  return h0;
}

// Joint order: torso_pitch, torso_roll, torso_yaw, shoulder_pitch, shoulder_roll,
// shoulder_yaw, elbow, wrist_prosup, wrist_pitch, wrist_yaw.
using ArmDh = std::array<DhLink, 10>;

inline constexpr ArmDh kRightArmV2 = {{
    {0.032, 0.0, 90.0, 0.0},
    {0.0, -0.0055, 90.0, -90.0},
    {-0.0233647, -0.1433, 90.0, -105.0},
    {0.0, -0.10774, 90.0, -90.0},
    {0.0, 0.0, -90.0, -90.0},
    {-0.015, -0.15228, -90.0, -105.0},
    {0.015, 0.0, 90.0, 0.0},
    {0.0, -0.1413, 90.0, -90.0},
    {0.0, 0.0, 90.0, 90.0},
    {0.0625, 0.02598, 0.0, 180.0},
}};

inline constexpr ArmDh kLeftArmV2 = {{
    {0.032, 0.0, 90.0, 0.0},
    {0.0, -0.0055, 90.0, -90.0},
    {0.0233647, -0.1433, -90.0, 105.0},
    {0.0, 0.10774, -90.0, 90.0},
    {0.0, 0.0, 90.0, -90.0},
    {0.015, 0.15228, -90.0, 75.0},
    {-0.015, 0.0, 90.0, 0.0},
    {0.0, 0.1413, 90.0, -90.0},
    {0.0, 0.0, 90.0, 90.0},
    {0.0625, -0.02598, 0.0, 0.0},
}};

// H = H0 * A1 * ... * An: the end-effector frame in the root frame. q in radians.
inline Eigen::Matrix4d dh_forward(const ArmDh& chain, std::span<const double> q_rad) {
  if (q_rad.size() != chain.size()) throw std::invalid_argument("dh_forward: wrong q size");
  Eigen::Matrix4d h = dh_base();
  for (size_t i = 0; i < chain.size(); ++i) h = h * dh_transform(chain[i], q_rad[i]);
  return h;
}

}  // namespace curious::test
