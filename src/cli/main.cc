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
#include "experiments/demo.h"
#include "experiments/exploration.h"
#include "experiments/figure_scripts.h"
#include "experiments/graph_study.h"
#include "experiments/icub_rig.h"
#include "experiments/near_table.h"
#include "experiments/physics_bench.h"
#include "render/render_run.h"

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

// check-safety: random attractors on the scene's rig; prints the result's JSON.
int run_safety_command(const std::string& safety_scene, std::uint64_t safety_seed, int attractors,
                       const std::string& model_dir, const std::string& reactive_config) {
  auto rig = experiments::make_icub_rig({.scene = experiments::parse_scene(safety_scene),
                                         .seed = safety_seed,
                                         .model_dir = model_dir,
                                         .reactive_config_path = reactive_config});
  evaluation::SafetyCheckOptions options;
  options.attractors = attractors;
  options.seed = safety_seed;
  std::cout << evaluation::to_json(evaluation::run_safety_check(rig, options)).dump(1) << "\n";
  return 0;
}

// plan: the planner's name becomes its enum here, at the edge; prints the result's JSON.
int run_plan_command(evaluation::PlanTrialOptions plan_options, const std::string& planner,
                     const std::string& model_dir) {
  plan_options.planner = evaluation::parse_planner(planner);
  plan_options.models_dir = model_dir;
  std::cout << evaluation::to_json(evaluation::run_plan_trials(plan_options)).dump(1) << "\n";
  return 0;
}

// compare-planners: writes planners.md, .json and .png in compare_out.
int run_compare_command(evaluation::ComparisonOptions compare_options,
                        const std::string& compare_out, const std::string& model_dir) {
  compare_options.models_dir = model_dir;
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
  std::string model_dir;
  app.add_option("--models", model_dir, "models directory (default: the source tree's models/)")
      ->check(CLI::ExistingDirectory);

  // demo
  auto* demo = app.add_subcommand("demo", "move each arm and the torso through part of its range");
  std::string demo_scene = "alone";
  bool real_time = false;
  demo->add_option("--scene", demo_scene, "alone or table");
  demo->add_flag("--real-time", real_time, "pace simulated time with the wall clock");

  // bench
  auto* bench = app.add_subcommand("bench", "physics and control speed, as one JSON object");
  std::string bench_scene = "alone";
  int bench_steps = 40000;
  bench->add_option("--scene", bench_scene, "alone or table");
  bench->add_option("--steps", bench_steps, "physics steps per measurement")->check(kPositive);

  // check-safety
  auto* safety = app.add_subcommand("check-safety", "fire random attractors, report violations");
  int attractors = 100;
  std::uint64_t safety_seed = 1;
  std::string safety_scene = "alone", reactive_config;
  safety->add_option("--attractors", attractors, "number of random attractors")->check(kPositive);
  safety->add_option("--seed", safety_seed, "random seed")->check(kSeed);
  safety->add_option("--scene", safety_scene, "alone or table");
  safety->add_option("--reactive-config", reactive_config, "JSON overriding the reactive defaults")
      ->check(CLI::ExistingFile);

  // explore
  auto* explore = app.add_subcommand("explore", "run an exploration experiment");
  std::string experiment = "single-arm", explorer = "curious", out_dir;
  int transitions = 4000;
  std::uint64_t seed = 1;
  bool overwrite = false, no_progress = false, until_covered = false;
  explore->add_option("--experiment", experiment, "single-arm or table")
      ->check(CLI::IsMember({"single-arm", "table"}));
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
  plan->add_option("--agent", plan_options.agent, "right_arm or left_arm");
  plan->add_option("--goal", plan_options.goal, "goal state index, or random");
  plan->add_option("--trials", plan_options.trials, "start/goal trials")->check(kPositive);
  plan->add_option("--seed", plan_options.seed, "random seed")->check(kSeed);
  plan->add_option("--planner", plan_planner, "mdp, graph or prm")
      ->check(CLI::IsMember({"mdp", "graph", "prm"}));
  plan->add_option("--scene", plan_options.scene, "alone or table (default: the run's)");
  plan->add_option("--disturb", plan_options.disturb_part, "torso: the torso moves on its own")
      ->check(CLI::IsMember({"torso"}));

  // compare-planners
  auto* compare = app.add_subcommand("compare-planners", "mdp, graph and PRM on the same pairs");
  evaluation::ComparisonOptions compare_options;
  std::string compare_out;
  compare->add_option("--model", compare_options.run_dir, "run directory holding the model")
      ->required();
  compare->add_option("--agent", compare_options.agent, "right_arm or left_arm");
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
      const auto scene = experiments::parse_scene(demo_scene);
      auto rig = experiments::make_icub_rig(
          {.scene = scene,
           .model_dir = model_dir,
           .pacing = real_time ? robot::Pacing::kRealTime : robot::Pacing::kAsFastAsPossible});
      return experiments::run_demo(rig, std::cout) == 0 ? 0 : 1;
    }
    if (*bench) {
      if (!model_dir.empty()) setenv("CURIOUS_MODELS", model_dir.c_str(), 1);
      const auto result =
          experiments::run_physics_bench({experiments::parse_scene(bench_scene), bench_steps});
      std::cout << result.dump(1) << "\n";
      return 0;
    }
    if (*safety) {
      return run_safety_command(safety_scene, safety_seed, attractors, model_dir, reactive_config);
    }
    if (*explore) {
      const bool table = experiment == "table";
      const auto scene = table ? experiments::Scene::kTable : experiments::Scene::kAlone;
      experiments::ExplorationOptions options;
      options.experiment = experiment;
      options.explorer = agent::parse_explorer(explorer);
      options.transitions = transitions;
      options.seed = seed;
      options.out_dir = out_dir;
      options.overwrite = overwrite;
      options.until_covered = until_covered;
      options.progress = !no_progress && isatty(STDERR_FILENO);
      options.ties = agent::parse_tie_rule(ties);
      options.schedule = experiments::parse_schedule(schedule);
      options.stop = &g_stop;
      auto rig = experiments::make_icub_rig({.scene = scene,
                                             .seed = seed,
                                             .model_dir = model_dir,
                                             .reactive_config_path = reactive_config,
                                             .imperfection = imperfection});
      if (table && !samples_path.empty()) {
        throw std::invalid_argument("--samples applies to the single-arm experiment only");
      }
      std::signal(SIGINT, on_interrupt);
      std::signal(SIGTERM, on_interrupt);
      experiments::ExplorationResult result;
      if (table) {
        const auto agents = experiments::table_agents();
        std::vector<std::string> hands;
        for (const auto& agent : agents) {
          hands.push_back(agent.name == "left_arm"    ? "l_hand"
                          : agent.name == "right_arm" ? "r_hand"
                                                      : "");
        }
        experiments::NearTableObserver near_table(*rig.controller, hands);
        result = experiments::run_exploration(rig, agents, options, &near_table);
      } else {
        experiments::AgentSpec arm = experiments::single_arm_agent();
        arm.samples_path = samples_path;
        result = experiments::run_exploration(rig, {arm}, options);
      }
      const auto& s = result.summary;
      if (s.contains("agents")) {
        int all = 0;
        for (const auto& [name, agent] : s["agents"].items())
          all += agent["transitions"].get<int>();
        std::cout << "explored " << all << " transitions of " << s["agents"].size() << " agents in "
                  << s["wall_seconds"] << " s (" << s["robot_seconds"] << " s of robot time)\n";
        for (const auto& [name, agent] : s["agents"].items()) {
          std::cout << "  " << name << ": " << agent["transitions"]
                    << " transitions, first full coverage at " << agent["first_full_coverage"];
          if (agent.contains("near_table"))
            std::cout << ", near the table in " << agent["near_table"];
          std::cout << "\n";
        }
      } else {
        std::cout << "explored " << s["transitions"] << " transitions in " << s["wall_seconds"]
                  << " s (" << s["robot_seconds"] << " s of robot time)\n";
        std::cout << "first full coverage at " << s["first_full_coverage"] << "\n";
      }
      std::cout << "run written to " << out_dir << "\n";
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
    if (*plan) return run_plan_command(plan_options, plan_planner, model_dir);
    if (*compare) return run_compare_command(compare_options, compare_out, model_dir);
    if (*render) {
      return render::render_run(render_dir, render_out,
                                model_dir.empty() ? experiments::default_model_dir() : model_dir,
                                std::cout);
    }
  } catch (const std::exception& e) {
    std::cerr << "curious: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
