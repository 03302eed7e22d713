// The `curious` command line: parses and checks arguments, runs one command of the
// experiments layer, prints its result. Errors are one line on stderr and a non-zero exit.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evaluation/plan_trials.h"
#include "evaluation/safety_check.h"
#include "experiments/body_events.h"
#include "experiments/demo.h"
#include "experiments/exploration.h"
#include "experiments/figure_scripts.h"
#include "experiments/graph_study.h"
#include "experiments/physics_bench.h"
#include "experiments/world.h"
#include "render/render_run.h"
#include "spec/experiment_spec.h"
#include "spec/robot_description.h"

namespace {

using namespace curious;

std::atomic<bool> g_stop{false};

void on_interrupt(int) { g_stop = true; }

int run_report(const std::vector<std::string>& run_dirs, const std::string& out_dir) {
  std::vector<std::string> args = run_dirs;
  if (!out_dir.empty()) {
    args.push_back("--out");
    args.push_back(out_dir);
  }
  return experiments::run_figure_script("report.py", args);
}

// The world of demo, bench and check-safety: a spec's, or the shipped spec a scene names.
spec::ExperimentSpec world_spec(const std::string& spec_path, const std::string& scene,
                                const std::string& robots_dir) {
  return spec::load_experiment_spec(spec_path.empty() ? spec::shipped_spec_path(scene) : spec_path,
                                    {{}, robots_dir});
}

// A reactive configuration file (JSON) over the spec's parameters; its strict_constraints
// switch the spec's on, so that the filled spec says what ran.
void apply_reactive_config(spec::ExperimentSpec& spec, const std::string& path) {
  if (path.empty()) return;
  auto& world = spec.world;
  const size_t rules = world.reactive.constraints.size();
  world.reactive =
      reactive::load_reactive_config(path, world.reactive, world.robot.strict_constraints);
  if (world.reactive.constraints.size() > rules) spec.strict_constraints = true;
}

void print_exploration(const nlohmann::json& s, const std::string& out_dir) {
  if (s.contains("agents")) {
    int all = 0;
    for (const auto& [name, agent] : s["agents"].items()) all += agent["transitions"].get<int>();
    std::cout << "explored " << all << " transitions of " << s["agents"].size() << " agents in "
              << s["wall_seconds"] << " s (" << s["robot_seconds"] << " s of robot time)\n";
    for (const auto& [name, agent] : s["agents"].items()) {
      std::cout << "  " << name << ": " << agent["transitions"]
                << " transitions, first full coverage at " << agent["first_full_coverage"];
      if (agent.contains("near_table")) std::cout << ", near the table in " << agent["near_table"];
      std::cout << "\n";
    }
  } else {
    std::cout << "explored " << s["transitions"] << " transitions in " << s["wall_seconds"]
              << " s (" << s["robot_seconds"] << " s of robot time)\n";
    std::cout << "first full coverage at " << s["first_full_coverage"] << "\n";
  }
  std::cout << "run written to " << out_dir << "\n";
}

// check-safety: random attractors on the scene's rig; prints the result's JSON.
int run_safety_command(spec::ExperimentSpec spec, std::uint64_t safety_seed, int attractors,
                       const std::string& reactive_config) {
  apply_reactive_config(spec, reactive_config);
  auto rig = experiments::make_rig(spec.world, safety_seed);
  evaluation::SafetyCheckOptions options;
  options.attractors = attractors;
  options.seed = safety_seed;
  std::cout << evaluation::to_json(evaluation::run_safety_check(rig, options)).dump(1) << "\n";
  return 0;
}

// plan: the planner's name becomes its enum here, at the edge; prints the result's JSON.
int run_plan_command(evaluation::PlanTrialOptions plan_options, const std::string& planner,
                     const std::string& robots_dir) {
  plan_options.planner = evaluation::parse_planner(planner);
  plan_options.robots_dir = robots_dir;
  std::cout << evaluation::to_json(evaluation::run_plan_trials(plan_options)).dump(1) << "\n";
  return 0;
}

// compare-planners: writes planners.md, .json and .png in compare_out.
int run_compare_command(evaluation::ComparisonOptions compare_options,
                        const std::string& compare_out, const std::string& robots_dir) {
  compare_options.robots_dir = robots_dir;
  evaluation::run_planner_comparison(compare_options, compare_out);
  std::cout << "wrote " << compare_out << "/planners.md, planners.json, planners.png\n";
  return 0;
}

}  // namespace

// CLI11 validator: a whole number >= 1, with a message a person reads.
const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      try {
        size_t used = 0;
        const long long value = std::stoll(text, &used);
        if (used == text.size() && value >= 1) return "";
      } catch (const std::exception&) {
      }
      return "must be a whole number >= 1, not '" + text + "'";
    },
    "POSITIVE");

// CLI11 validator: a seed, a whole number >= 0 (an unsigned parse would wrap -1 around).
const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      const bool digits =
          !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
      return digits && text.size() <= 19 ? "" : "must be a whole number >= 0, not '" + text + "'";
    },
    "SEED");

int main(int argc, char** argv) {
  CLI::App app{"curious: a curious agent learns a Markov model of the iCub's configuration space"};
  app.require_subcommand(1);
  std::string robots_dir;
  app.add_option("--robots", robots_dir,
                 "robot descriptions directory, for specs naming a robot by name (default: the "
                 "source tree's robots/)")
      ->check(CLI::ExistingDirectory);

  // demo
  auto* demo = app.add_subcommand("demo", "move each body part through part of its range");
  std::string demo_scene = "alone", demo_spec;
  bool real_time = false;
  demo->add_option("--scene", demo_scene, "alone or table")
      ->check(CLI::IsMember({"alone", "table"}));
  demo->add_option("--spec", demo_spec, "a spec file: its robot and scene")
      ->check(CLI::ExistingFile);
  demo->add_flag("--real-time", real_time, "pace simulated time with the wall clock");

  // bench
  auto* bench = app.add_subcommand("bench", "physics and control speed, as one JSON object");
  std::string bench_scene = "alone", bench_spec;
  int bench_steps = 40000;
  bench->add_option("--scene", bench_scene, "alone or table")
      ->check(CLI::IsMember({"alone", "table"}));
  bench->add_option("--spec", bench_spec, "a spec file: its world and first agent")
      ->check(CLI::ExistingFile);
  bench->add_option("--steps", bench_steps, "physics steps per measurement")->check(kPositive);

  // check-safety
  auto* safety = app.add_subcommand("check-safety", "fire random attractors, report violations");
  int attractors = 100;
  std::uint64_t safety_seed = 1;
  std::string safety_scene = "alone", safety_spec, reactive_config;
  safety->add_option("--attractors", attractors, "number of random attractors")->check(kPositive);
  safety->add_option("--seed", safety_seed, "random seed")->check(kSeed);
  safety->add_option("--scene", safety_scene, "alone or table")
      ->check(CLI::IsMember({"alone", "table"}));
  safety->add_option("--spec", safety_spec, "a spec file: its robot and scene")
      ->check(CLI::ExistingFile);
  safety->add_option("--reactive-config", reactive_config, "JSON overriding the reactive defaults")
      ->check(CLI::ExistingFile);

  // explore
  auto* explore = app.add_subcommand("explore", "run an exploration experiment");
  std::string experiment = "single-arm", explorer = "curious", out_dir;
  int transitions = 4000;
  std::uint64_t seed = 1;
  bool overwrite = false, no_progress = false, until_covered = false;
  std::string spec_path;
  std::vector<std::string> set_values;
  auto* experiment_option =
      explore->add_option("--experiment", experiment, "single-arm or table (shipped specs)")
          ->check(CLI::IsMember({"single-arm", "table"}));
  explore->add_option("--spec", spec_path, "a spec file (docs/spec-format.md)")
      ->check(CLI::ExistingFile)
      ->excludes(experiment_option);
  explore->add_option("--set", set_values, "KEY=VALUE: override any key of the spec (repeatable)");
  explore->add_option("--explorer", explorer, "curious, random or least-tried")
      ->check(CLI::IsMember({"curious", "random", "least-tried"}));
  explore->add_option("--transitions", transitions, "transitions of each agent")->check(kPositive);
  std::string ties = "random", schedule = "lockstep";
  double imperfection = 1.0;
  explore
      ->add_option("--ties", ties,
                   "how equidistant goals are chosen: random (default), index (lower first) or "
                   "reciprocal (random, reverse actions first)")
      ->check(CLI::IsMember({"random", "index", "reciprocal", "balanced"}));
  explore
      ->add_option("--schedule", schedule,
                   "table: lockstep (default; all agents start together) or async")
      ->check(CLI::IsMember({"lockstep", "async"}));
  explore
      ->add_option("--imperfection", imperfection,
                   "scale of the simulated robot's imperfections (noise, backlash, cable "
                   "compliance, friction): 0 ideal, 1 default")
      ->check(CLI::Range(0.0, 10.0));
  explore->add_option("--seed", seed, "random seed (robot noise and explorer choices)")
      ->check(kSeed);
  explore->add_option("--out", out_dir, "run directory to write")->required();
  explore->add_flag("--overwrite", overwrite, "replace a run already in --out");
  std::string samples_path;
  explore
      ->add_option("--samples", samples_path,
                   "single-arm: a file of samples instead of the lattice (one normalised "
                   "configuration per line)")
      ->check(CLI::ExistingFile);
  explore->add_flag("--no-progress", no_progress, "no progress bar even on a terminal");
  explore->add_flag("--until-covered", until_covered,
                    "stop once every state-action was tried (--transitions is then a cap)");
  explore->add_option("--reactive-config", reactive_config, "JSON overriding the reactive defaults")
      ->check(CLI::ExistingFile);

  // report
  auto* report = app.add_subcommand("report", "draw the figures of one or several runs");
  std::vector<std::string> report_dirs;
  std::string figures_dir;
  report->add_option("runs", report_dirs, "run directories")->required();
  report->add_option("--out", figures_dir, "figure directory (required for several runs)");

  // render
  auto* render = app.add_subcommand("render", "pictures of a run: snapshots and a pose composite");
  std::string render_dir, render_out;
  render->add_option("run", render_dir, "run directory")->required();
  render->add_option("--out", render_out, "figure directory (default: RUN/figures)");

  // plan
  auto* plan = app.add_subcommand("plan", "use a learned model as a motion planner, measured");
  evaluation::PlanTrialOptions plan_options;
  std::string plan_planner = "mdp";
  plan->add_option("--model", plan_options.run_dir, "run directory holding the model")->required();
  plan->add_option("--agent", plan_options.agent, "an agent of the run (default: its first)");
  plan->add_option("--goal", plan_options.goal, "goal state index, or random");
  plan->add_option("--trials", plan_options.trials, "start/goal trials")->check(kPositive);
  plan->add_option("--seed", plan_options.seed, "random seed")->check(kSeed);
  plan->add_option("--planner", plan_planner, "mdp, graph or prm")
      ->check(CLI::IsMember({"mdp", "graph", "prm"}));
  plan->add_option("--scene", plan_options.scene, "alone or table (default: the run's world)")
      ->check(CLI::IsMember({"alone", "table"}));
  plan->add_option("--disturb", plan_options.disturb_part,
                   "an agent of the world whose part moves on its own meanwhile");

  // compare-planners
  auto* compare = app.add_subcommand("compare-planners", "mdp, graph and PRM on the same pairs");
  evaluation::ComparisonOptions compare_options;
  std::string compare_out;
  compare->add_option("--model", compare_options.run_dir, "run directory holding the model")
      ->required();
  compare->add_option("--agent", compare_options.agent, "an agent of the run (default: its first)");
  compare->add_option("--trials", compare_options.trials, "start/goal pairs")->check(kPositive);
  compare->add_option("--seed", compare_options.seed, "random seed")->check(kSeed);
  compare->add_option("--out", compare_out, "directory for planners.md, .json, .png")->required();

  // graph
  auto* graph = app.add_subcommand(
      "graph", "the state graph's shape and idealised coverage (no robot), as JSON, per seed");
  experiments::GraphStudyOptions graph_options;
  std::string graph_ties = "random";
  int graph_seeds = 10;
  graph->add_option("--samples", graph_options.samples_path, "a sample file instead of the lattice")
      ->check(CLI::ExistingFile);
  graph->add_option("--dims", graph_options.dims, "lattice dimensions (default 4, the arm)")
      ->check(CLI::Range(1, 5));  // 3^5 states, 7776 state-actions: seconds
  graph->add_option("--ties", graph_ties, "random, index, reciprocal or balanced")
      ->check(CLI::IsMember({"random", "index", "reciprocal", "balanced"}));
  graph->add_option("--seeds", graph_seeds, "seeds 1..N (default 10)")->check(kPositive);

  // A first word that is neither an option nor a command is a mistyped command.
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const auto* command : app.get_subcommands({})) {
      known = known || command->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + command->get_name();
    }
    if (!known) {
      std::cerr << "curious: unknown command '" << argv[1] << "' (known: " << names << ")\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "curious: " << e.what() << "\n";
    return 2;
  }

  try {
    if (*demo) {
      auto world = world_spec(demo_spec, demo_scene, robots_dir).world;
      auto rig = experiments::make_rig(
          world, 1, real_time ? robot::Pacing::kRealTime : robot::Pacing::kAsFastAsPossible);
      return experiments::run_demo(rig, std::cout) == 0 ? 0 : 1;
    }
    if (*bench) {
      const auto spec = world_spec(bench_spec, bench_scene, robots_dir);
      const auto result = experiments::run_physics_bench({spec.world, spec.agents[0], bench_steps});
      std::cout << result.dump(1) << "\n";
      return 0;
    }
    if (*safety) {
      return run_safety_command(world_spec(safety_spec, safety_scene, robots_dir), safety_seed,
                                attractors, reactive_config);
    }
    if (*explore) {
      spec::SpecOverrides overrides{{}, robots_dir};
      for (const std::string& item : set_values) {
        const auto eq = item.find('=');
        if (eq == std::string::npos) {
          throw std::invalid_argument("--set '" + item + "': expected KEY=VALUE");
        }
        overrides.set.emplace_back(item.substr(0, eq), item.substr(eq + 1));
      }
      // The usual flags override the spec's values, given or not: their defaults are the
      // shipped specs' (curious, 4000 transitions, seed 1).
      if (explore->count("--explorer")) overrides.set.emplace_back("explorer.kind", explorer);
      if (explore->count("--transitions")) {
        overrides.set.emplace_back("transitions", std::to_string(transitions));
      }
      if (explore->count("--seed")) overrides.set.emplace_back("seed", std::to_string(seed));
      if (explore->count("--schedule")) overrides.set.emplace_back("schedule", schedule);
      if (explore->count("--imperfection")) {
        overrides.set.emplace_back("imperfection", std::to_string(imperfection));
      }
      if (until_covered) overrides.set.emplace_back("until_covered", "true");
      auto spec = spec::load_experiment_spec(
          spec_path.empty() ? spec::shipped_spec_path(experiment) : spec_path, overrides);
      if (explore->count("--ties")) {
        for (auto& agent : spec.agents) agent.ties = agent::parse_tie_rule(ties);
      }
      if (!samples_path.empty()) {
        if (spec.agents.size() != 1) {
          throw std::invalid_argument("--samples applies to an experiment of one agent only");
        }
        spec.agents[0].samples_path = std::filesystem::absolute(samples_path).string();
      }
      apply_reactive_config(spec, reactive_config);

      experiments::ExplorationOptions options;
      options.experiment = spec.name;
      options.explorer = spec.explorer;
      options.value_iteration = spec.value_iteration;
      options.transitions = spec.transitions;
      options.seed = spec.seed;
      options.schedule = spec.schedule;
      options.until_covered = spec.until_covered;
      options.pose_interval_s = spec.pose_interval_s;
      options.out_dir = out_dir;
      options.overwrite = overwrite;
      options.progress = !no_progress && isatty(STDERR_FILENO);
      options.stop = &g_stop;
      options.extra_files = {{"spec.yaml", spec::spec_to_yaml(spec)}};
      auto rig = experiments::make_rig(spec.world, spec.seed);
      std::vector<std::string> agent_names;
      for (const auto& agent : spec.agents) agent_names.push_back(agent.name);
      std::unique_ptr<experiments::BodyEventObserver> events;
      if (!spec.events.empty()) {
        events = std::make_unique<experiments::BodyEventObserver>(*rig.controller, spec.events,
                                                                  agent_names);
      }
      std::signal(SIGINT, on_interrupt);
      std::signal(SIGTERM, on_interrupt);
      const auto result = experiments::run_exploration(rig, spec.agents, options, events.get());
      print_exploration(result.summary, out_dir);
      return result.interrupted ? 130 : 0;
    }
    if (*report) return run_report(report_dirs, figures_dir);
    if (*graph) {
      graph_options.ties = agent::parse_tie_rule(graph_ties);
      graph_options.seeds.clear();
      for (int seed = 1; seed <= graph_seeds; ++seed) graph_options.seeds.push_back(seed);
      const auto runs = experiments::run_graph_study(graph_options);
      std::cout << experiments::graph_study_to_json(graph_options, runs).dump(1) << "\n";
      return 0;
    }
    if (*plan) return run_plan_command(plan_options, plan_planner, robots_dir);
    if (*compare) return run_compare_command(compare_options, compare_out, robots_dir);
    if (*render) {
      const auto world = spec::load_run_spec(render_dir, robots_dir).world;
      std::optional<render::Camera> camera;
      if (const auto& view = world.robot.camera) {
        camera = render::Camera{view->lookat_m, view->distance_m, view->azimuth_deg,
                                view->elevation_deg};
      }
      return render::render_run(render_dir, render_out, experiments::world_model(world), camera,
                                std::cout);
    }
  } catch (const std::exception& e) {
    std::cerr << "curious: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
