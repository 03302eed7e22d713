// A run directory's records for curious.load_run: transitions, replayed models, the
// trajectory and the agents' names, read from its run database (read-only: a running run is
// not disturbed).
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "exploration/exploration.h"
#include "exploration/part_agent.h"
#include "python/bindings.h"
#include "run_store/run_database.h"

namespace curious::python {

namespace {

py::dict transitions_dict(const std::vector<experiments::TransitionRow>& rows) {
  const auto n = static_cast<py::ssize_t>(rows.size());
  py::array_t<int> index(n), state(n), action(n), goal(n), next_state(n);
  py::array_t<double> start(n), duration(n), reward(n);
  py::list agent, ending;
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& row = rows[static_cast<size_t>(i)];
    index.mutable_at(i) = row.n;
    state.mutable_at(i) = row.state;
    action.mutable_at(i) = row.action;
    goal.mutable_at(i) = row.goal;
    next_state.mutable_at(i) = row.outcome;
    start.mutable_at(i) = row.start_robot_s;
    duration.mutable_at(i) = row.duration_s;
    reward.mutable_at(i) = row.reward;
    agent.append(row.agent);
    ending.append(row.ending);
  }
  py::dict d;
  d["agent"] = agent;
  d["transition"] = index;
  d["state"] = state;
  d["action"] = action;
  d["goal"] = goal;
  d["next_state"] = next_state;
  d["start_robot_s"] = start;
  d["duration_s"] = duration;
  d["ending"] = ending;
  d["reward"] = reward;
  py::list start_deg, final_deg, events;
  for (const auto& row : rows) {
    start_deg.append(vector_array<double>(row.start_deg));
    final_deg.append(vector_array<double>(row.final_deg));
    py::dict e;
    for (const auto& [name, happened] : row.events) e[py::str(name)] = happened;
    events.append(e);
  }
  d["start_deg"] = start_deg;
  d["final_deg"] = final_deg;
  d["events"] = events;
  return d;
}

// Every agent's model of a run that has no model files yet (one in progress, or killed):
// its committed transitions replayed into an optimistic model, as a resume would.
py::dict replayed_models(const std::string& dir, const std::string& robots_dir) {
  const spec::ExperimentSpec spec = spec::load_run_spec(dir, robots_dir);
  const auto database = experiments::RunDatabase::open_for_reading(dir);
  py::dict models;
  for (const auto& agent_spec : spec.agents) {
    agent::TransitionModel model(experiments::state_space_for(agent_spec, spec.seed));
    model.initialise_optimistic();
    for (const auto& row : database.transitions(agent_spec.name)) {
      model.observe(row.state, row.action, row.outcome);
    }
    models[py::str(agent_spec.name)] = ModelRef(std::move(model));
  }
  return models;
}

// For each normalised sample of an agent's learned joints, the reactive layer's rules it
// breaks (margin < 0, ReactiveController::constraint_margins), the rest of the robot at the
// run's starting pose: the run's constrained goals (issue 30's time course), read from the
// layer that enforces the rules rather than worked out a second way.
std::vector<std::vector<std::string>> broken_rules(const std::string& dir, const std::string& name,
                                                   const std::vector<std::vector<double>>& samples,
                                                   const std::string& robots_dir) {
  const spec::ExperimentSpec spec = spec::load_run_spec(dir, robots_dir);
  const auto agent_spec = std::find_if(spec.agents.begin(), spec.agents.end(),
                                       [&](const auto& a) { return a.name == name; });
  if (agent_spec == spec.agents.end()) {
    std::string known;
    for (const auto& a : spec.agents) known += (known.empty() ? "" : ", ") + a.name;
    throw std::invalid_argument("agent: the run in '" + dir + "' has no agent '" + name +
                                "' (agents: " + known + ")");
  }
  const experiments::Rig rig = experiments::make_rig(spec.world, spec.seed);
  const reactive::ReactiveController& controller = *rig.controller;
  const experiments::PartAgent part(name, controller, agent_spec->part, agent_spec->learned_joints);
  const std::vector<int>& joints = controller.part_joints(part.part());
  std::vector<std::vector<std::string>> broken;
  for (const auto& sample : samples) {
    if (static_cast<int>(sample.size()) != part.dims()) {
      throw std::invalid_argument("samples: a sample of " + std::to_string(sample.size()) +
                                  " values, agent '" + name + "' learns " +
                                  std::to_string(part.dims()) + " joints");
    }
    std::vector<double> q(controller.positions_deg().begin(), controller.positions_deg().end());
    const std::vector<double> attractor = part.attractor_at(part.learned_deg_of(sample));
    for (size_t j = 0; j < joints.size(); ++j) q[static_cast<size_t>(joints[j])] = attractor[j];
    const std::vector<double> margins = controller.constraint_margins(q);
    std::vector<std::string> names;
    for (size_t r = 0; r < margins.size(); ++r) {
      if (margins[r] < 0.0) names.push_back(controller.constraint_names()[r]);
    }
    broken.push_back(names);
  }
  return broken;
}

}  // namespace

void bind_runs(py::module_& m) {
  m.def(
      "_run_transitions",
      [](const std::string& dir) {
        require_path(dir + "/run.sqlite", "run database");
        return transitions_dict(experiments::RunDatabase::open_for_reading(dir).transitions());
      },
      py::arg("dir"));
  m.def("_replayed_models", &replayed_models, py::arg("dir"), py::arg("robots_dir"));
  m.def(
      "_run_trajectory",
      [](const std::string& dir) {
        require_path(dir + "/run.sqlite", "run database");
        const auto rows = experiments::RunDatabase::open_for_reading(dir).trajectory();
        const size_t joints = rows.empty() ? 0 : rows.front().q_deg.size();
        py::array_t<double> robot_s(static_cast<py::ssize_t>(rows.size()));
        py::array_t<double> q_deg({rows.size(), joints});
        auto t = robot_s.mutable_unchecked<1>();
        auto q = q_deg.mutable_unchecked<2>();
        for (size_t i = 0; i < rows.size(); ++i) {
          if (rows[i].q_deg.size() != joints) {
            throw std::runtime_error("run database '" + dir + "/run.sqlite': trajectory sample " +
                                     std::to_string(i + 1) + " has " +
                                     std::to_string(rows[i].q_deg.size()) + " joints, not " +
                                     std::to_string(joints));
          }
          t(static_cast<py::ssize_t>(i)) = rows[i].robot_s;
          for (size_t j = 0; j < joints; ++j) {
            q(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = rows[i].q_deg[j];
          }
        }
        return py::make_tuple(robot_s, q_deg);
      },
      py::arg("dir"));
  m.def(
      "_run_agents",
      [](const std::string& dir) {
        require_path(dir + "/run.sqlite", "run database");
        const std::string text = experiments::RunDatabase::open_for_reading(dir).meta("agents");
        const nlohmann::json agents = nlohmann::json::parse(text, nullptr, false);
        std::vector<std::string> names;
        if (agents.is_array()) {
          for (const auto& name : agents) {
            if (name.is_string()) names.push_back(name.get<std::string>());
          }
        }
        if (names.empty() || names.size() != agents.size()) {
          throw std::runtime_error("run database '" + dir +
                                   "/run.sqlite': meta 'agents' is not a list of names");
        }
        return names;
      },
      py::arg("dir"));
  m.def("_require_path", &require_path, py::arg("path"), py::arg("what"));
  m.def("_broken_rules", &broken_rules, py::arg("dir"), py::arg("agent"), py::arg("samples"),
        py::arg("robots_dir"));
}

}  // namespace curious::python
