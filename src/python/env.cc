// curious._Environment: a thin layer over experiments::Environment (the rig driven one
// action at a time from outside), which curious.Env and MultiAgentEnv wrap in Python.
#include <pybind11/stl.h>

#include <atomic>

#include "exploration/environment.h"
#include "python/bindings.h"

namespace curious::python {

namespace {

py::dict observation_dict(const experiments::Environment& env, int agent) {
  const auto obs = env.observation(agent);
  py::dict d;
  d["state"] = obs.state;
  d["q_deg"] = vector_array<double>(obs.q_deg);
  d["num_actions"] = obs.num_actions;
  return d;
}

py::dict step_dict(const experiments::AgentStep& step) {
  py::dict d;
  d["state"] = step.state;
  d["action"] = step.action;
  d["goal"] = step.goal;
  d["next_state"] = step.next_state;
  d["reward"] = step.reward;
  d["ending"] = step.ending;
  d["grew"] = step.grew;
  py::dict events;
  for (const auto& [name, happened] : step.events) events[py::str(name)] = happened;
  d["events"] = events;
  d["started_s"] = step.started_s;
  d["duration_s"] = step.duration_s;
  d["limits"] = step.limits;
  d["constraints"] = step.constraints;
  d["fields"] = step.fields;
  return d;
}

// The environment for Python: the robot moves without the GIL, so another Python thread
// could reach the same environment meanwhile; it is refused instead of racing.
struct PyEnvironment {
  PyEnvironment(const spec::ExperimentSpec& spec, std::uint64_t seed)
      : env(environment_of(spec), spec.agents, seed, spec.events) {}

  // A run's stopping rules an environment cannot honour: whoever steps it decides when to
  // stop. Refused in one line rather than ignored.
  static experiments::WorldSpec environment_of(const spec::ExperimentSpec& spec) {
    if (spec.until_covered) {
      throw std::invalid_argument(
          "until_covered: an environment cannot take it: the caller "
          "decides when to stop");
    }
    if (spec.robot_seconds > 0.0) {
      throw std::invalid_argument(
          "robot_seconds: an environment cannot take it: the caller "
          "decides when to stop");
    }
    for (const auto& agent : spec.agents) {
      if (agent.explorer) {
        throw std::invalid_argument("agents." + agent.name +
                                    ".explorer: an environment cannot take it: the caller "
                                    "chooses every action");
      }
    }
    return spec.world;
  }

  // Called with the GIL held, which orders every check against every other.
  experiments::Environment& idle() {
    if (busy) {
      throw std::runtime_error("this environment is stepping or resetting in another thread");
    }
    return env;
  }
  struct Busy {
    explicit Busy(PyEnvironment& self) : self(self) {
      self.idle();
      self.busy = true;
    }
    ~Busy() { self.busy = false; }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;
    PyEnvironment& self;
  };

  experiments::Environment env;
  std::atomic<bool> busy{false};
};

}  // namespace

void bind_env(py::module_& m) {
  py::class_<PyEnvironment>(m, "_Environment")
      .def(py::init([](const std::string& experiment_or_spec, std::uint64_t seed,
                       const std::vector<std::pair<std::string, std::string>>& set,
                       const std::string& robots_dir) {
             const auto spec = read_spec(experiment_or_spec, set, robots_dir);
             return std::make_unique<PyEnvironment>(spec, seed);
           }),
           py::arg("experiment"), py::arg("seed"), py::arg("set"), py::arg("robots_dir"))
      .def("reset",
           [](PyEnvironment& self, std::uint64_t seed) {
             PyEnvironment::Busy busy(self);
             py::gil_scoped_release release;
             self.env.reset(seed);
           })
      .def_property_readonly("num_agents",
                             [](PyEnvironment& self) { return self.idle().num_agents(); })
      .def("agent_name",
           [](PyEnvironment& self, int agent) { return self.idle().agent_name(agent); })
      .def("agent_index", [](PyEnvironment& self,
                             const std::string& name) { return self.idle().agent_index(name); })
      .def("learned_joints",
           [](PyEnvironment& self, int agent) { return self.idle().learned_joints(agent); })
      .def("space", [](PyEnvironment& self, int agent) { return self.idle().space(agent); })
      .def(
          "model",
          [](PyEnvironment& self, int agent) { return ModelRef(self.idle().model(agent)); },
          "a copy of the agent's model as it is now")
      .def("observation",
           [](PyEnvironment& self, int agent) { return observation_dict(self.idle(), agent); })
      .def("ready", [](PyEnvironment& self, int agent) { return self.idle().ready(agent); })
      .def("transitions",
           [](PyEnvironment& self, int agent) { return self.idle().transitions(agent); })
      .def("robot_seconds", [](PyEnvironment& self) { return self.idle().robot_seconds(); })
      .def("step", [](PyEnvironment& self, const std::vector<std::pair<int, int>>& actions) {
        std::vector<experiments::AgentStep> steps;
        {
          PyEnvironment::Busy busy(self);
          py::gil_scoped_release release;
          steps = self.env.step(actions);
        }
        py::list out;
        for (const auto& step : steps) out.append(py::make_tuple(step.agent, step_dict(step)));
        return out;
      });
}

}  // namespace curious::python
