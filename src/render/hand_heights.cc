#include "render/hand_heights.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "render/geom_extent.h"
#include "render/stand.h"

namespace curious::render {
namespace {

int depth(const mjModel* m, int body) {
  int n = 0;
  for (int b = body; b > 0; b = m->body_parentid[b]) ++n;
  return n;
}

// The nearest body at or above `body` that has a joint; 0 (the world) if none.
int jointed_ancestor(const mjModel* m, int body) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (m->body_jntnum[b] > 0) return b;
  }
  return 0;
}

// The part's end body, or -1 when it has bodies below it (no hand).
int hand_of(const mjModel* m, const BodyPartChain& part) {
  std::vector<bool> own(static_cast<std::size_t>(m->nbody), false);
  for (const std::string& name : part.joints) {
    const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (joint < 0) {
      throw std::runtime_error("part '" + part.name + "': the model has no joint '" + name + "'");
    }
    own[static_cast<std::size_t>(m->jnt_bodyid[joint])] = true;
  }
  int end = -1;
  for (int b = 1; b < m->nbody; ++b) {
    if (!own[static_cast<std::size_t>(jointed_ancestor(m, b))]) continue;
    if (end < 0 || depth(m, b) > depth(m, end)) end = b;
  }
  if (end < 0) return -1;
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_parentid[b] == end) return -1;
  }
  return end;
}

double lowest_point(const mjModel* m, const mjData* d, int body) {
  double lowest = d->xpos[3 * body + 2];
  bool any = false;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != body || m->geom_type[g] == mjGEOM_PLANE) continue;
    const double bottom = d->geom_xpos[3 * g + 2] - geom_world_reach(m, d, g, 2);
    lowest = any ? std::min(lowest, bottom) : bottom;
    any = true;
  }
  return lowest;
}

}  // namespace

HandHeights measure_hand_heights(const robot::MjcfSource& source, const Trajectory& trajectory,
                                 const SelectedPoses& poses,
                                 const std::vector<BodyPartChain>& parts) {
  const robot::MjModelPtr model = robot::load_mjcf(source);
  const mjModel* m = model.get();
  const robot::MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_kinematics(m, d);
  const std::vector<FreeTop> tops = free_standing_tops(m, d);
  if (tops.empty()) {
    throw std::runtime_error("the run's world has no table: no fixed, flat box stands free");
  }
  const FreeTop& table = *std::max_element(
      tops.begin(), tops.end(),
      [](const FreeTop& a, const FreeTop& b) { return a.area_m2() < b.area_m2(); });
  HandHeights heights;
  const char* table_name = mj_id2name(m, mjOBJ_GEOM, table.geom);
  heights.table_geom = table_name ? table_name : "geom " + std::to_string(table.geom);
  heights.table_top_z_m = table.upper_m[2];

  std::vector<int> hands;
  for (const BodyPartChain& part : parts) {
    const int hand = hand_of(m, part);
    if (hand < 0) continue;
    hands.push_back(hand);
    heights.parts.push_back(part.name);
    const char* name = mj_id2name(m, mjOBJ_BODY, hand);
    heights.hand_bodies.push_back(name ? name : "body " + std::to_string(hand));
  }
  if (hands.empty())
    throw std::runtime_error("no body part of the run ends in a body with nothing below it");

  std::vector<int> address;  // qpos address of each trajectory column
  for (const std::string& name : trajectory.joint_names) {
    const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (joint < 0) throw std::runtime_error("the model has no joint '" + name + "'");
    address.push_back(m->jnt_qposadr[joint]);
  }
  for (const std::size_t row : poses.rows) {
    mj_resetData(m, d);
    const auto& q = trajectory.q_deg.at(row);
    for (std::size_t j = 0; j < address.size(); ++j) d->qpos[address[j]] = q[j] * mjPI / 180.0;
    mj_kinematics(m, d);
    std::vector<double> pose;
    for (const int hand : hands) pose.push_back(lowest_point(m, d, hand) - heights.table_top_z_m);
    heights.rows.push_back(row);
    heights.robot_s.push_back(trajectory.robot_s[row]);
    heights.height_m.push_back(std::move(pose));
  }
  return heights;
}

nlohmann::json to_json(const HandHeights& heights, const SelectedPoses& poses) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < heights.rows.size(); ++i) {
    nlohmann::json by_part = nlohmann::json::object();
    for (std::size_t p = 0; p < heights.parts.size(); ++p) {
      by_part[heights.parts[p]] = heights.height_m[i][p];
    }
    rows.push_back(
        {{"row", heights.rows[i]}, {"robot_s", heights.robot_s[i]}, {"height_m", by_part}});
  }
  return {{"window",
           {{"from_s", poses.window.from_s},
            {"to_s", poses.window.to_s},
            {"cut_at_end", poses.window.cut_at_end}}},
          {"every_s", poses.every_s ? nlohmann::json(*poses.every_s) : nlohmann::json(nullptr)},
          {"table_geom", heights.table_geom},
          {"table_top_z_m", heights.table_top_z_m},
          {"parts", heights.parts},
          {"hand_bodies", heights.hand_bodies},
          {"poses", rows}};
}

}  // namespace curious::render
