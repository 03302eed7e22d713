// curious.StateSpace, curious.TransitionModel, kl_divergence and value_iteration: the agent
// layer's classes and functions, with Python's indices and arrays checked.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "agent/model_io.h"
#include "agent/value_iteration.h"
#include "python/bindings.h"

namespace curious::python {

namespace {

agent::Connectivity connectivity(int k, const std::string& ties, std::uint64_t tie_seed) {
  if (k != -1 && k < 1) throw std::invalid_argument("k must be positive (or -1 for 2^dims)");
  return {k, agent::parse_tie_rule(ties), tie_seed};
}

// StateSpace: the Voronoi states, their actions and goals (agent/state_space.h).
void bind_state_space(py::module_& m) {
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
}

// TransitionModel, owned or borrowed (ModelRef): Algorithm 1's counts and rewards.
void bind_transition_model(py::module_& m) {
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
}

// The functions over a model: Equation 6's divergence, Algorithm 3's values.
void bind_model_functions(py::module_& m) {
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
}

}  // namespace

void bind_agent(py::module_& m) {
  bind_state_space(m);
  bind_transition_model(m);
  bind_model_functions(m);
}

}  // namespace curious::python
