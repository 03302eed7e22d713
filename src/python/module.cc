// curious._core: thin pybind11 bindings over the C++ layers, for the package in
// src/python/curious (docs/python.md). Nothing is implemented twice: the classes are the
// agent layer's, the environment is experiments::Environment, explore() is the CLI's
// exploration of a spec. What Python passes in is checked here or by the C++ it reaches;
// errors arrive as ValueError (bad values, bad specs), FileNotFoundError (a path that is
// not there), TypeError (pybind11's) or curious.Error (everything else), with the CLI's
// one-line messages.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/model_io.h"
#include "agent/value_iteration.h"
#include "common/json_file.h"
#include "common/state_buffer.h"
#include "exploration/environment.h"
#include "exploration/exploration.h"
#include "run_store/run_database.h"
#include "spec/experiment_spec.h"
#include "spec/spec_node.h"
#include "spec/spec_run.h"

namespace py = pybind11;
using namespace curious;

namespace {

[[noreturn]] void throw_file_not_found(const std::string& message) {
  PyErr_SetString(PyExc_FileNotFoundError, message.c_str());
  throw py::error_already_set();
}

void require_path(const std::string& path, const std::string& what) {
  if (path.empty()) throw std::invalid_argument(what + ": an empty path");
  if (!std::filesystem::exists(path)) throw_file_not_found(what + " '" + path + "' does not exist");
}

// --- the transition model, owned or borrowed ----------------------------------------------
//
// Python sees one TransitionModel class. It either owns its model (made in Python, or
// loaded) or borrows an explorer's, which Python may keep a reference to after the run is
// over: a borrowed model checks that its owner is alive on every use, so a stale
// reference raises instead of reading freed memory.
class ModelRef {
 public:
  explicit ModelRef(agent::TransitionModel model)
      : owned_(std::make_shared<agent::TransitionModel>(std::move(model))),
        model_(owned_.get()),
        alive_(std::make_shared<bool>(true)) {}
  ModelRef(const agent::TransitionModel* model, std::shared_ptr<bool> alive)
      : model_(model), alive_(std::move(alive)) {}

  const agent::TransitionModel& get() const {
    if (!*alive_) {
      throw std::runtime_error(
          "this model belonged to an explorer whose run has ended; copy() it during the run");
    }
    return *model_;
  }
  agent::TransitionModel& mutable_model() {
    if (!owned_) {
      throw std::invalid_argument(
          "this model belongs to a running explorer and is read-only; copy() it first");
    }
    return *owned_;
  }

 private:
  std::shared_ptr<agent::TransitionModel> owned_;
  const agent::TransitionModel* model_;
  std::shared_ptr<bool> alive_;
};

void check_state(const agent::StateSpace& space, int s, const char* what = "state") {
  if (s < 0 || s >= space.num_states()) {
    throw std::invalid_argument(std::string(what) + " " + std::to_string(s) + " out of range [0, " +
                                std::to_string(space.num_states()) + ")");
  }
}

void check_state_action(const agent::StateSpace& space, int s, int a) {
  check_state(space, s);
  if (a < 0 || a >= space.num_actions(s)) {
    throw std::invalid_argument("action " + std::to_string(a) + " out of range [0, " +
                                std::to_string(space.num_actions(s)) + ") in state " +
                                std::to_string(s));
  }
}

// A per-state-action vector as a (states, k) array.
template <typename T>
py::array_t<T> per_state_action(const agent::StateSpace& space, std::span<const T> values) {
  // A grown space's states may have more than k actions: no rectangle holds them.
  if (space.max_actions() != space.k()) {
    throw std::invalid_argument("a grown state space has " + std::to_string(space.k()) + " to " +
                                std::to_string(space.max_actions()) +
                                " actions per state; read it per state");
  }
  py::array_t<T> out({space.num_states(), space.k()});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

template <typename T>
py::array_t<T> vector_array(std::span<const T> values) {
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

std::vector<double> finite_vector(const py::array_t<double, py::array::forcecast>& array,
                                  const char* what) {
  if (array.ndim() != 1) throw std::invalid_argument(std::string(what) + ": expected a 1-D array");
  std::vector<double> values(array.data(), array.data() + array.size());
  for (double x : values) {
    if (!std::isfinite(x))
      throw std::invalid_argument(std::string(what) + ": a value is not finite");
  }
  return values;
}

agent::Connectivity connectivity(int k, const std::string& ties, std::uint64_t tie_seed) {
  if (k != -1 && k < 1) throw std::invalid_argument("k must be positive (or -1 for 2^dims)");
  return {k, agent::parse_tie_rule(ties), tie_seed};
}

// --- explorers written in Python -------------------------------------------------------------
//
// An agent::Explorer whose choices are a Python object's: choose(state, model) -> action,
// and optionally observe(state, action, next_state), get_state() -> bytes and
// set_state(bytes), the last two for checkpoints (a resumed run continues bit for bit only
// if the object's own state, its random generator say, is saved). The model is updated
// here, as every explorer's, before the object's observe() sees the transition.
class PythonExplorer : public agent::Explorer {
 public:
  PythonExplorer(const agent::StateSpace& space, std::uint64_t seed, py::object object,
                 std::string name)
      : Explorer(space, seed),
        object_(std::move(object)),
        name_(std::move(name)),
        alive_(std::make_shared<bool>(true)) {
    py::gil_scoped_acquire gil;
    model_ref_ = py::cast(ModelRef(&model_, alive_));
    has_observe_ = py::hasattr(object_, "observe");
    // A get_state() that fails would fail at the first checkpoint, which is written
    // with the run directory: try it now, while nothing is written yet.
    save_state();
  }
  ~PythonExplorer() override {
    *alive_ = false;
    py::gil_scoped_acquire gil;
    model_ref_ = py::object();
    object_ = py::object();
  }

  std::string_view name() const override { return name_; }

  int choose_action(int state) override {
    py::gil_scoped_acquire gil;
    const py::object chosen = object_.attr("choose")(state, model_ref_);
    // Any integer (numpy's too: np.argmax gives one), through operator.index; not a bool.
    PyObject* index = py::isinstance<py::bool_>(chosen) ? nullptr : PyNumber_Index(chosen.ptr());
    if (index == nullptr) {
      PyErr_Clear();
      throw std::invalid_argument("explorer '" + name_ + "': choose() returned " +
                                  std::string(py::str(py::type::of(chosen).attr("__name__"))) +
                                  ", not an action index (int)");
    }
    int overflow = 0;
    const long long action = PyLong_AsLongLongAndOverflow(index, &overflow);
    Py_DECREF(index);
    const int n = space().num_actions(state);
    if (overflow != 0) {
      throw std::invalid_argument("explorer '" + name_ + "': choose() returned an action out of " +
                                  "range [0, " + std::to_string(n) + ") in state " +
                                  std::to_string(state));
    }
    if (action < 0 || action >= n) {
      throw std::invalid_argument("explorer '" + name_ + "': choose() returned action " +
                                  std::to_string(action) + ", out of range [0, " +
                                  std::to_string(n) + ") in state " + std::to_string(state));
    }
    return static_cast<int>(action);
  }

  void observe(int s, int a, int s_next) override {
    // Under the GIL: Python threads may be reading the model lent to choose().
    py::gil_scoped_acquire gil;
    Explorer::observe(s, a, s_next);
    if (!has_observe_) return;
    object_.attr("observe")(s, a, s_next);
  }

  std::string save_state() const override {
    common::StateWriter out;
    out.put(Explorer::save_state());
    py::gil_scoped_acquire gil;
    const bool has = py::hasattr(object_, "get_state");
    out.put<int>(has ? 1 : 0);
    if (has) {
      const py::object state = object_.attr("get_state")();
      if (!py::isinstance<py::bytes>(state)) {
        throw std::invalid_argument("explorer '" + name_ + "': get_state() must return bytes");
      }
      out.put(state.cast<std::string>());
    }
    return out.data();
  }

  void restore_state(const std::string& state) override {
    common::StateReader in(state);
    Explorer::restore_state(in.get_string());
    if (in.get<int>() != 1) return;
    const std::string saved = in.get_string();
    py::gil_scoped_acquire gil;
    if (!py::hasattr(object_, "set_state")) {
      throw std::invalid_argument("explorer '" + name_ +
                                  "': the run saved its state (get_state), but it has no "
                                  "set_state to restore it");
    }
    object_.attr("set_state")(py::bytes(saved));
  }

 private:
  py::object object_;
  std::string name_;
  std::shared_ptr<bool> alive_;
  py::object model_ref_;
  bool has_observe_ = false;
};

// --- Ctrl-C during a run ---------------------------------------------------------------------

std::atomic<bool> g_stop{false};
std::mutex g_interrupt_mutex;
int g_explorations = 0;  // under g_interrupt_mutex
struct sigaction g_previous_interrupt {};

// SIGINT sets g_stop while explorations run without the GIL, so that the C++ loop stops
// after the transitions under way; it then calls Python's own handler, which interrupts
// Python code (an explorer's choose()) with KeyboardInterrupt. Installed by the first of
// concurrent explorations and restored by the last; a Ctrl-C stops them all.
void on_interrupt(int signal) {
  g_stop = true;
  if (g_previous_interrupt.sa_handler != SIG_DFL && g_previous_interrupt.sa_handler != SIG_IGN &&
      !(g_previous_interrupt.sa_flags & SA_SIGINFO)) {
    g_previous_interrupt.sa_handler(signal);
  }
}

class StopOnInterrupt {
 public:
  StopOnInterrupt() {
    std::lock_guard<std::mutex> lock(g_interrupt_mutex);
    if (g_explorations++ == 0) {
      g_stop = false;
      struct sigaction action {};
      action.sa_handler = on_interrupt;
      sigemptyset(&action.sa_mask);
      sigaction(SIGINT, &action, &g_previous_interrupt);
    }
  }
  ~StopOnInterrupt() {
    std::lock_guard<std::mutex> lock(g_interrupt_mutex);
    if (--g_explorations == 0) sigaction(SIGINT, &g_previous_interrupt, nullptr);
  }
  StopOnInterrupt(const StopOnInterrupt&) = delete;
  StopOnInterrupt& operator=(const StopOnInterrupt&) = delete;
};

// --- specs from Python's arguments ----------------------------------------------------------

// A shipped experiment's name or a spec file, with --set overrides.
spec::ExperimentSpec read_spec(const std::string& experiment_or_spec,
                               const std::vector<std::pair<std::string, std::string>>& set,
                               const std::string& robots_dir) {
  std::string path = experiment_or_spec;
  if (!std::filesystem::exists(path)) {
    const bool looks_like_file =
        path.find('/') != std::string::npos || path.ends_with(".yaml") || path.ends_with(".yml");
    if (looks_like_file) require_path(path, "spec file");
    path = spec::shipped_spec_by_name(path);
  }
  return spec::load_experiment_spec(path, {set, robots_dir});
}

// --- the environment ------------------------------------------------------------------------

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
      : env(spec.world, spec.agents, seed, spec.events) {}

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

// --- runs -----------------------------------------------------------------------------------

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

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "curious: curiosity-driven learning of a robot's Markov model (C++ core)";
  static py::exception<std::runtime_error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const spec::SpecError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::out_of_range& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::exception& e) {
      error(e.what());
    }
  });

  // --- agent layer ---
  py::class_<agent::StateSpace>(m, "StateSpace")
      .def_static(
          "lattice",
          [](int dims, std::vector<double> levels, int k, const std::string& ties,
             std::uint64_t tie_seed) {
            if (dims < 1 || dims > 12) throw std::invalid_argument("dims must be in [1, 12]");
            return agent::StateSpace::lattice(dims, levels, connectivity(k, ties, tie_seed));
          },
          py::arg("dims"), py::arg("levels") = std::vector<double>{0.25, 0.5, 0.75},
          py::arg("k") = -1, py::arg("ties") = "random", py::arg("tie_seed") = 0)
      .def_static(
          "from_samples",
          [](const py::array_t<double, py::array::forcecast>& samples, int k,
             const std::string& ties, std::uint64_t tie_seed) {
            if (samples.ndim() != 2) {
              throw std::invalid_argument("samples: expected a 2-D array (samples x dims)");
            }
            std::vector<std::vector<double>> rows(static_cast<size_t>(samples.shape(0)));
            auto view = samples.unchecked<2>();
            for (py::ssize_t i = 0; i < samples.shape(0); ++i) {
              for (py::ssize_t j = 0; j < samples.shape(1); ++j) {
                if (!std::isfinite(view(i, j))) {
                  throw std::invalid_argument("samples: a value is not finite");
                }
                rows[static_cast<size_t>(i)].push_back(view(i, j));
              }
            }
            return agent::StateSpace::from_samples(rows, connectivity(k, ties, tie_seed));
          },
          py::arg("samples"), py::arg("k") = -1, py::arg("ties") = "random",
          py::arg("tie_seed") = 0)
      .def_static(
          "from_file",
          [](const std::string& path, int k, const std::string& ties, std::uint64_t tie_seed) {
            require_path(path, "sample file");
            return agent::StateSpace::from_file(path, connectivity(k, ties, tie_seed));
          },
          py::arg("path"), py::arg("k") = -1, py::arg("ties") = "random", py::arg("tie_seed") = 0)
      .def_property_readonly("dims", &agent::StateSpace::dims)
      .def_property_readonly("num_states", &agent::StateSpace::num_states)
      .def_property_readonly("k", &agent::StateSpace::k)
      .def_property_readonly("num_state_actions", &agent::StateSpace::num_state_actions)
      .def_property_readonly(
          "ties", [](const agent::StateSpace& s) { return agent::tie_rule_name(s.tie_rule()); })
      .def(
          "num_actions",
          [](const agent::StateSpace& s, int state) {
            check_state(s, state);
            return s.num_actions(state);
          },
          py::arg("state"))
      .def(
          "goals",
          [](const agent::StateSpace& s, int state) {
            check_state(s, state);
            std::vector<int> goals;
            for (int a = 0; a < s.num_actions(state); ++a) goals.push_back(s.goal(state, a));
            return vector_array<int>(goals);
          },
          py::arg("state"), "the goal state of each action of `state`, in action order")
      .def(
          "goal",
          [](const agent::StateSpace& s, int state, int action) {
            check_state_action(s, state, action);
            return s.goal(state, action);
          },
          py::arg("state"), py::arg("action"))
      .def(
          "sample",
          [](const agent::StateSpace& s, int state) {
            check_state(s, state);
            return vector_array<double>(s.sample(state));
          },
          py::arg("state"), "the state's sample, normalised coordinates")
      .def_property_readonly("samples",
                             [](const agent::StateSpace& s) {
                               py::array_t<double> out({s.num_states(), s.dims()});
                               for (int i = 0; i < s.num_states(); ++i) {
                                 const auto x = s.sample(i);
                                 std::copy(x.begin(), x.end(), out.mutable_data(i, 0));
                               }
                               return out;
                             })
      .def(
          "locate",
          [](const agent::StateSpace& s, const py::array_t<double, py::array::forcecast>& q) {
            const auto point = finite_vector(q, "locate");
            if (static_cast<int>(point.size()) != s.dims()) {
              throw std::invalid_argument("locate: expected " + std::to_string(s.dims()) +
                                          " normalised coordinates, got " +
                                          std::to_string(point.size()));
            }
            return s.nearest_state(point);
          },
          py::arg("q"), "the state whose region holds the normalised point q")
      .def("graph_shape",
           [](const agent::StateSpace& s) {
             const auto g = s.graph_shape();
             py::dict d;
             d["in_degree_min"] = g.in_degree_min;
             d["in_degree_median"] = g.in_degree_median;
             d["in_degree_max"] = g.in_degree_max;
             d["without_reverse"] = g.without_reverse;
             return d;
           })
      .def("__repr__", [](const agent::StateSpace& s) {
        return "StateSpace(dims=" + std::to_string(s.dims()) +
               ", states=" + std::to_string(s.num_states()) + ", k=" + std::to_string(s.k()) +
               ", ties=" + agent::tie_rule_name(s.tie_rule()) + ")";
      });

  py::class_<ModelRef>(m, "TransitionModel")
      .def(py::init([](const agent::StateSpace& space, bool optimistic) {
             agent::TransitionModel model(space);
             if (optimistic) model.initialise_optimistic();
             return ModelRef(std::move(model));
           }),
           py::arg("space"), py::arg("optimistic") = true)
      .def_static(
          "load",
          [](const std::string& path) {
            require_path(path, "model file");
            return ModelRef(agent::load_model(path).model);
          },
          py::arg("path"), "a model file (model.json)")
      .def("copy", [](const ModelRef& r) { return ModelRef(r.get()); })
      .def_property_readonly("space", [](const ModelRef& r) { return r.get().space(); })
      .def(
          "observe",
          [](ModelRef& r, int s, int a, int s_next) {
            const auto& space = r.get().space();
            check_state_action(space, s, a);
            check_state(space, s_next, "next state");
            return r.mutable_model().observe(s, a, s_next);
          },
          py::arg("state"), py::arg("action"), py::arg("next_state"),
          "Algorithm 1: counts (s, a) -> s'; returns the new reward R(s, a)")
      .def(
          "T",
          [](const ModelRef& r, int s, int a) {
            const auto& model = r.get();
            check_state_action(model.space(), s, a);
            // Zero but for the model's bins: the outcomes never seen have none.
            py::array_t<double> out(model.space().num_states());
            std::fill(out.mutable_data(), out.mutable_data() + out.size(), 0.0);
            for (const auto& bin : model.outcomes(s, a)) {
              out.mutable_at(bin.state) = model.probability(s, a, bin.state);
            }
            return out;
          },
          py::arg("state"), py::arg("action"), "T(s, a, .) over every state")
      .def(
          "outcomes",
          [](const ModelRef& r, int s, int a) {
            check_state_action(r.get().space(), s, a);
            std::vector<std::pair<int, int>> out;
            for (const auto& bin : r.get().outcomes(s, a)) out.emplace_back(bin.state, bin.count);
            return out;
          },
          py::arg("state"), py::arg("action"),
          "the non-empty bins (next state, count) of T(s, a), in the order first seen")
      .def(
          "reward",
          [](const ModelRef& r, int s, int a) {
            check_state_action(r.get().space(), s, a);
            return r.get().reward(s, a);
          },
          py::arg("state"), py::arg("action"))
      .def_property_readonly(
          "rewards",
          [](const ModelRef& r) {
            return per_state_action<double>(r.get().space(), r.get().rewards());
          },
          "R(s, a), shape (states, k)")
      .def(
          "tries",
          [](const ModelRef& r, int s, int a) {
            check_state_action(r.get().space(), s, a);
            return r.get().tries(s, a);
          },
          py::arg("state"), py::arg("action"))
      .def_property_readonly(
          "tries_array",
          [](const ModelRef& r) { return per_state_action<int>(r.get().space(), r.get().tries()); },
          "real tries of every (s, a), shape (states, k)")
      .def(
          "visits",
          [](const ModelRef& r, int s) {
            check_state(r.get().space(), s);
            return r.get().visits(s);
          },
          py::arg("state"))
      .def_property_readonly(
          "visits_array", [](const ModelRef& r) { return vector_array<int>(r.get().visits()); },
          "real transitions that ended in each state, shape (states,)");

  m.def(
      "kl_divergence",
      [](const py::array_t<double, py::array::forcecast>& p,
         const py::array_t<double, py::array::forcecast>& t) {
        const auto pv = finite_vector(p, "p"), tv = finite_vector(t, "t");
        return agent::kl_divergence(pv, tv);
      },
      py::arg("p_counts"), py::arg("t_counts"), "Equation 6: D_KL(P || T) of two count vectors");

  m.def(
      "value_iteration",
      [](const ModelRef& r, std::optional<py::array_t<double, py::array::forcecast>> rewards,
         double gamma, double delta, std::optional<int> goal, int max_sweeps) {
        const auto& model = r.get();
        if (!(gamma >= 0.0 && gamma < 1.0)) throw std::invalid_argument("gamma must be in [0, 1)");
        if (!(delta > 0.0) || !std::isfinite(delta))
          throw std::invalid_argument("delta must be positive");
        if (max_sweeps < 1) throw std::invalid_argument("max_sweeps must be positive");
        if (goal) check_state(model.space(), *goal, "goal");
        std::vector<double> reward;
        if (rewards) {
          const py::array_t<double, py::array::forcecast> flat =
              rewards->reshape({static_cast<py::ssize_t>(rewards->size())});
          reward = finite_vector(flat, "rewards");
          if (static_cast<int>(reward.size()) != model.space().num_state_actions()) {
            throw std::invalid_argument(
                "rewards: expected " + std::to_string(model.space().num_state_actions()) +
                " values (states x k), got " + std::to_string(reward.size()));
          }
        } else if (!goal) {
          const auto own = model.rewards();
          reward.assign(own.begin(), own.end());
        }
        // With the GIL held: another thread may observe() into the same model.
        agent::ValueIterationOptions options;
        options.gamma = gamma;
        options.delta = delta;
        options.max_sweeps = max_sweeps;
        options.goal_state = goal;
        const agent::ValueIterationResult result = agent::value_iteration(model, reward, options);
        py::dict d;
        d["state_action_values"] =
            per_state_action<double>(model.space(), result.state_action_values);
        d["state_values"] = vector_array<double>(result.state_values);
        d["sweeps"] = result.sweeps;
        d["converged"] = result.converged;
        return d;
      },
      py::arg("model"), py::arg("rewards") = py::none(), py::arg("gamma") = 0.9,
      py::arg("delta") = 0.001, py::arg("goal") = py::none(), py::arg("max_sweeps") = 10000,
      "Algorithm 3 over the model; rewards default to its intrinsic ones (none with a goal)");

  // --- the environment ---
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

  // --- explorations and runs ---
  m.def(
      "_explore",
      [](const std::string& experiment_or_spec, py::object explorer, std::optional<int> transitions,
         std::optional<std::uint64_t> seed, const std::string& out, bool overwrite, bool resume,
         std::vector<std::pair<std::string, std::string>> set, const std::string& robots_dir,
         bool progress) {
        if (out.empty()) throw std::invalid_argument("out: a run directory is required");
        std::string external, built_in;
        if (explorer.is_none()) {
          // The spec's explorer.
        } else if (py::isinstance<py::str>(explorer)) {
          built_in = explorer.cast<std::string>();
          if (!resume) set.emplace_back("explorer.kind", built_in);
        } else {
          if (!py::hasattr(explorer, "choose")) {
            throw std::invalid_argument(
                "explorer: expected a built-in explorer's name or an object with "
                "choose(state, model)");
          }
          external = py::hasattr(explorer, "name")
                         ? py::str(explorer.attr("name")).cast<std::string>()
                         : py::str(py::type::of(explorer).attr("__name__")).cast<std::string>();
          if (!resume) {
            set.emplace_back("explorer.kind", "external");
            set.emplace_back("explorer.name", external);
          }
        }
        if (transitions) set.emplace_back("transitions", std::to_string(*transitions));
        if (seed) set.emplace_back("seed", std::to_string(*seed));
        spec::ExperimentSpec spec;
        if (resume) {
          require_path(out + "/run.sqlite", "run database");
          const auto stored = experiments::RunDatabase::open_for_reading(out).meta("spec");
          const std::string origin = out + "/run.sqlite";
          spec = spec::load_experiment_spec_text(stored, origin, {set, robots_dir});
          // A run is continued as it was made: only more transitions may be asked for.
          spec::ExperimentSpec as_made =
              spec::load_experiment_spec_text(stored, origin, {{}, robots_dir});
          const std::string given = external.empty() ? built_in : external;
          const bool python_made = !as_made.external_explorer.empty();
          if (python_made && external.empty()) {
            throw std::invalid_argument("resume: the run in '" + out + "' was made by explorer '" +
                                        as_made.external_explorer +
                                        "' (Python): give that object as explorer");
          }
          if (!given.empty() && given != spec::explorer_label(as_made)) {
            throw std::invalid_argument("resume: explorer '" + given +
                                        "' contradicts the run in '" + out + "', made by '" +
                                        spec::explorer_label(as_made) + "'");
          }
          as_made.transitions = spec.transitions;
          if (spec::spec_to_yaml(as_made) != spec::spec_to_yaml(spec)) {
            throw std::invalid_argument("resume: the arguments contradict the run in '" + out +
                                        "' (its settings are in its spec.yaml); only "
                                        "transitions may change");
          }
          spec::check_resume_extends(out, spec.transitions, "transitions");
          if (spec::run_is_complete(out, spec.transitions)) {
            // As the CLI's "nothing to do": the run is what it was.
            return py::make_tuple(
                common::read_json_file(out + "/summary.json", "run summary").dump(), false);
          }
        } else {
          spec = read_spec(experiment_or_spec, set, robots_dir);
        }
        if (!spec.external_explorer.empty() && external.empty()) {
          throw std::invalid_argument("the spec's explorer '" + spec.external_explorer +
                                      "' is external: give the object as explorer");
        }
        auto rig = experiments::make_rig(spec.world, spec.seed);
        experiments::ExplorationOptions options = spec::exploration_options(spec);
        options.out_dir = out;
        options.overwrite = overwrite;
        options.resume = resume;
        options.progress = progress;
        options.meta = spec::run_meta(spec, rig);
        if (!external.empty()) {
          options.make_explorer = [explorer, external](const agent::StateSpace& space,
                                                       std::uint64_t explorer_seed, int) {
            // Called while the robot's loop runs without the GIL; the object is copied.
            py::gil_scoped_acquire gil;
            return std::make_unique<PythonExplorer>(space, explorer_seed, explorer, external);
          };
        }
        const auto events = spec::event_observer(spec, rig);
        // Ctrl-C stops the run after the transitions under way, with the run written, as
        // in the CLI; Python's own handler is back before KeyboardInterrupt is raised.
        options.stop = &g_stop;
        experiments::ExplorationResult result;
        {
          StopOnInterrupt stop_on_interrupt;
          py::gil_scoped_release release;
          result = experiments::run_exploration(rig, spec.agents, options, events.get());
        }
        return py::make_tuple(result.summary.dump(), result.interrupted);
      },
      py::arg("experiment"), py::arg("explorer"), py::arg("transitions"), py::arg("seed"),
      py::arg("out"), py::arg("overwrite"), py::arg("resume"), py::arg("set"),
      py::arg("robots_dir"), py::arg("progress"));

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
  m.def("explorer_names", [] {
    std::vector<std::string> names;
    for (auto kind : {agent::ExplorerKind::kCurious, agent::ExplorerKind::kRandom,
                      agent::ExplorerKind::kLeastTried}) {
      names.push_back(agent::explorer_name(kind));
    }
    return names;
  });
}
