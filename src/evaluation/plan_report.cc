#include "evaluation/plan_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "run_store/output_dir.h"

namespace curious::evaluation {

nlohmann::json to_json(const PlanTrialResult& result) {
  nlohmann::json j;
  const auto distance_or_null = [](const std::optional<int>& distance) {
    return distance ? nlohmann::json(*distance) : nlohmann::json();
  };
  if (result.build) {
    const planning::PrmBuildCost& b = *result.build;
    j["build"] = {{"validity_checks", b.validity_checks},
                  {"wall_s", b.wall_time_s},
                  {"vertices", b.vertices},
                  {"edges", b.edges},
                  {"components", b.components}};
  }
  const auto or_null = [](const std::optional<double>& value) {
    return value ? nlohmann::json(*value) : nlohmann::json();
  };
  nlohmann::json runs = nlohmann::json::array();
  for (const TrialRun& run : result.runs) {
    nlohmann::json path = nlohmann::json::array();
    for (const TrialStep& step : run.path) {
      path.push_back(
          {{"aimed", step.aimed}, {"state", step.state}, {"end", step.end}, {"deg", step.deg}});
    }
    runs.push_back({{"pair", run.pair},
                    {"start", run.start},
                    {"goal", run.goal},
                    {"distance", distance_or_null(run.distance)},
                    {"reached", run.reached},
                    {"reached_within_tolerance", run.reached_within_tolerance},
                    {"final_distance_deg", run.final_distance_deg},
                    {"first_attempt", run.first_attempt},
                    {"steps", run.steps},
                    {"off_plan_steps", run.off_plan_steps},
                    {"replans", run.replans},
                    {"queries", run.queries},
                    {"validity_checks", run.validity_checks},
                    {"start_redraws", run.start_redraws},
                    {"contacts", run.contacts},
                    {"timeouts", run.timeouts},
                    {"set_aside", run.set_aside},
                    {"goal_projected", run.goal_projected},
                    {"graph_steps", run.graph_steps},
                    {"robot_seconds", run.robot_seconds},
                    {"plan_wall_ms", run.plan_wall_ms},
                    {"cause", run.cause},
                    {"path", path}});
  }
  nlohmann::json failed = nlohmann::json::array();
  for (const TrialFailure& failure : result.failed_trials) {
    failed.push_back({{"trial", failure.trial},
                      {"start", failure.start},
                      {"goal", failure.goal},
                      {"final_state", failure.final_state},
                      {"steps", failure.steps},
                      {"cause", failure.cause}});
  }
  nlohmann::json failures = nlohmann::json::object();
  for (const auto& [cause, count] : result.failures) failures[cause] = count;
  j["planner"] = planner_name(result.planner);
  if (result.planner == Planner::kMdp) j["off_plan_cost"] = result.off_plan_cost;
  j["belief"] = belief_name(result.belief);
  j["tolerance_deg"] = result.tolerance_deg;
  j["min_distance"] = result.min_distance;
  if (result.distance_bin) j["distance"] = distance_or_null(result.distance);
  j["agent"] = result.agent;
  j["model"] = result.model;
  j["scene"] = result.scene;
  j["scenario"] = result.scenario;
  j["disturb"] = result.disturb_part.empty() ? "none" : result.disturb_part;
  j["seed"] = result.seed;
  j["trials"] = result.trials;
  j["reached"] = result.reached;
  j["reach_rate"] = result.reach_rate;
  j["reached_within_tolerance"] = result.reached_within_tolerance;
  j["within_tolerance_rate"] = result.within_tolerance_rate;
  j["first_attempt_success"] = result.first_attempt_success;
  j["first_attempt_rate"] = result.first_attempt_rate;
  j["off_plan_step_share"] = or_null(result.off_plan_step_share);
  j["mean_steps"] = or_null(result.mean_steps);
  j["mean_robot_seconds"] = or_null(result.mean_robot_seconds);
  j["robot_seconds_quartiles"] = result.robot_seconds_quartiles
                                     ? nlohmann::json(*result.robot_seconds_quartiles)
                                     : nlohmann::json();
  j["contacts"] = result.contacts;
  j["trials_with_contact"] = result.trials_with_contact;
  j["timeouts"] = result.timeouts;
  j["replans"] = result.replans;
  j["goals_projected"] = result.goals_projected;
  j["goals_skipped"] = result.goals_skipped;
  j["failures"] = std::move(failures);
  j["plan_wall_ms"] = result.plan_wall_ms;
  j["queries"] = result.queries;
  if (result.query_validity_checks) j["query_validity_checks"] = *result.query_validity_checks;
  if (result.disturb_moves) j["disturb_moves"] = *result.disturb_moves;
  j["start_redraws"] = result.start_redraws;
  if (!result.distance_bin) {
    nlohmann::json bins = nlohmann::json::array();
    for (const PlanTrialResult& bin : result.by_distance) {
      nlohmann::json record = to_json(bin);
      record.erase("runs");
      record.erase("failed_trials");
      bins.push_back(std::move(record));
    }
    j["by_distance"] = std::move(bins);
  }
  j["failed_trials"] = std::move(failed);
  j["runs"] = std::move(runs);
  return j;
}

namespace {

nlohmann::json per_model_json(const PlannerSummary& summary) {
  const auto list = [](const std::vector<std::optional<double>>& values) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : values) out.push_back(v ? nlohmann::json(*v) : nlohmann::json());
    return out;
  };
  return {{"reach_rate", summary.reach_rate},
          {"first_attempt_rate", summary.first_attempt_rate},
          {"off_plan_step_share", list(summary.off_plan_step_share)},
          {"mean_robot_seconds", list(summary.mean_robot_seconds)}};
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::string number_or_dash(const std::optional<double>& value, int digits) {
  return value ? fixed(*value, digits) : "-";
}

std::string planner_label(Planner planner, double off_plan_cost) {
  std::string label = planner_name(planner);
  if (planner == Planner::kMdp && off_plan_cost > 0.0) {
    std::ostringstream cost;
    cost << off_plan_cost;
    label += " (cost " + cost.str() + ")";
  }
  return label;
}

// "min-max" of the per-model values, as percentages or plain numbers.
std::string spread(const std::vector<double>& values, double scale, int digits) {
  if (values.empty()) return "-";
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return fixed(scale * *low, digits) + "-" + fixed(scale * *high, digits);
}

std::string causes(const std::map<std::string, int>& failures) {
  std::string text;
  for (const auto& [cause, count] : failures) {
    text += (text.empty() ? "" : ", ") + cause + " " + std::to_string(count);
  }
  return text.empty() ? "-" : text;
}

}  // namespace

std::string markdown_tables(const PlannerComparison& comparison) {
  std::ostringstream md;
  md << "# Planners on the same start/goal pairs\n\n"
     << "Agent " << comparison.agent << "; " << comparison.models.size() << " model(s), "
     << comparison.trials << " pairs each, model i's pairs and world from seed " << comparison.seed
     << " + i:";
  for (const ModelComparison& model : comparison.models) md << " `" << model.model << "`";
  const PlanTrialResult* any =
      comparison.summaries.empty() ? nullptr : &comparison.summaries.front().pooled;
  if (any) {
    md << ". Belief " << belief_name(any->belief) << "; pairs at least " << any->min_distance
       << " actions apart; within tolerance: the learned joints within "
       << fixed(any->tolerance_deg, 1) << " degrees of the goal's configuration";
  }
  md << ".\n\nReached: the goal state. First attempt: reached with no step off the plan (per "
        "model: min-max). Off plan: "
        "the share of steps that ended elsewhere than the state they aimed at. Steps and robot "
        "time: over the trials that reached (robot time: median and quartiles). Contacts: steps "
        "during which one of the world's events happened (the spec's events: bodies near each "
        "other). "
        "Goals projected: invalid goal samples replaced by the nearest valid configuration in "
        "their region, for every planner alike.\n\n";
  std::string scenario;
  for (const PlannerSummary& summary : comparison.summaries) {
    if (summary.key.scenario != scenario) {
      scenario = summary.key.scenario;
      md << "\n## " << scenario << "\n\n"
         << "| planner | reached | within tolerance | first attempt | per model | off plan | "
            "mean steps | robot time (s) | contacts | timeouts | replans | goals projected | "
            "failures |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    }
    const PlanTrialResult& r = summary.pooled;
    const std::string robot = r.robot_seconds_quartiles
                                  ? fixed((*r.robot_seconds_quartiles)[1], 1) + " (" +
                                        fixed((*r.robot_seconds_quartiles)[0], 1) + "-" +
                                        fixed((*r.robot_seconds_quartiles)[2], 1) + ")"
                                  : "-";
    md << "| " << planner_label(summary.key.planner, summary.key.off_plan_cost) << " | "
       << r.reached << "/" << r.trials << " | " << r.reached_within_tolerance << "/" << r.trials
       << " | " << fixed(100.0 * r.first_attempt_rate, 0) << " % | "
       << spread(summary.first_attempt_rate, 100.0, 0) << " % | "
       << (r.off_plan_step_share ? fixed(100.0 * *r.off_plan_step_share, 1) + " %" : "-") << " | "
       << number_or_dash(r.mean_steps, 2) << " | " << robot << " | " << r.contacts << " | "
       << r.timeouts << " | " << r.replans << " | " << r.goals_projected << " | "
       << causes(r.failures) << " |\n";
  }
  md << "\n## By query distance\n\n"
     << "Distance: the fewest tried actions from start to goal (-: no path).\n\n"
     << "| scenario | planner | distance | reached | within tolerance | first attempt | "
        "failures |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const PlannerSummary& summary : comparison.summaries) {
    for (const PlanTrialResult& bin : summary.pooled.by_distance) {
      md << "| " << summary.key.scenario << " | "
         << planner_label(summary.key.planner, summary.key.off_plan_cost) << " | "
         << (bin.distance ? std::to_string(*bin.distance) : "-") << " | " << bin.reached << "/"
         << bin.trials << " | " << bin.reached_within_tolerance << "/" << bin.trials << " | "
         << fixed(100.0 * bin.first_attempt_rate, 0) << " % | " << causes(bin.failures) << " |\n";
    }
  }
  if (!comparison.tests.empty()) {
    md << "\n## Paired tests on the shared pairs\n\n"
       << "McNemar (exact) on first-attempt success over every pair; Wilcoxon signed-rank "
          "(exact) on robot time over the pairs both reached, difference first - second.\n\n"
       << "| scenario | first | second | pairs | only first / only second | McNemar p | both "
          "reached | median difference (s) | Wilcoxon p |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    int unpaired = 0;
    for (const PairedComparison& t : comparison.tests) unpaired += t.unpaired;
    for (const PairedComparison& t : comparison.tests) {
      md << "| " << t.first.scenario << " | "
         << planner_label(t.first.planner, t.first.off_plan_cost) << " | "
         << planner_name(t.second.planner) << " | " << t.pairs << " | "
         << t.first_attempt.only_first << " / " << t.first_attempt.only_second << " | "
         << fixed(t.first_attempt.p_value, 4) << " | " << t.both_reached << " | "
         << fixed(t.robot_seconds.median_difference, 2) << " | "
         << fixed(t.robot_seconds.p_value, 4) << " |\n";
    }
    if (unpaired > 0) {
      md << "\n"
         << unpaired << " trial(s) left out of the tests above: the two planners' "
         << "starts differ (a start one of them could not reach was redrawn).\n";
    }
  }
  md << "\n## PRM build cost (once per model and scenario, before any query)\n\n"
     << "| model | scenario | validity checks | wall time (s) | vertices | edges | components |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const ModelComparison& model : comparison.models) {
    for (const PlanTrialResult& run : model.runs) {
      if (!run.build) continue;
      const planning::PrmBuildCost& b = *run.build;
      md << "| `" << model.run_dir << "` | " << run.scenario << " | " << b.validity_checks << " | "
         << fixed(b.wall_time_s, 2) << " | " << b.vertices << " | " << b.edges << " | "
         << b.components << " |\n";
    }
  }
  if (!comparison.skipped.empty()) {
    md << "\nSkipped:\n\n";
    for (const std::string& why : comparison.skipped) md << "- " << why << "\n";
  }
  return md.str();
}

nlohmann::json to_json(const PlannerComparison& comparison) {
  nlohmann::json j;
  j["agent"] = comparison.agent;
  j["trials"] = comparison.trials;
  j["seed"] = comparison.seed;
  j["models"] = nlohmann::json::array();
  for (const ModelComparison& model : comparison.models) {
    nlohmann::json pair_list = nlohmann::json::array();
    for (const TrialPair& pair : model.pairs) pair_list.push_back({pair.start, pair.goal});
    nlohmann::json runs = nlohmann::json::array();
    for (const PlanTrialResult& run : model.runs) runs.push_back(to_json(run));
    j["models"].push_back({{"run_dir", model.run_dir},
                           {"model", model.model},
                           {"seed", model.seed},
                           {"pairs", pair_list},
                           {"runs", runs}});
  }
  j["runs"] = nlohmann::json::array();
  for (const PlannerSummary& summary : comparison.summaries) {
    nlohmann::json run = to_json(summary.pooled);
    run.erase("runs");
    run.erase("failed_trials");
    run["models"] = summary.reach_rate.size();
    run["per_model"] = per_model_json(summary);
    j["runs"].push_back(std::move(run));
  }
  j["tests"] = nlohmann::json::array();
  for (const PairedComparison& t : comparison.tests) {
    j["tests"].push_back({{"scenario", t.first.scenario},
                          {"first", planner_name(t.first.planner)},
                          {"first_off_plan_cost", t.first.off_plan_cost},
                          {"second", planner_name(t.second.planner)},
                          {"pairs", t.pairs},
                          {"unpaired", t.unpaired},
                          {"both_reached", t.both_reached},
                          {"mcnemar",
                           {{"only_first", t.first_attempt.only_first},
                            {"only_second", t.first_attempt.only_second},
                            {"p_value", t.first_attempt.p_value}}},
                          {"wilcoxon_robot_seconds",
                           {{"pairs", t.robot_seconds.pairs},
                            {"positive_rank_sum", t.robot_seconds.positive_rank_sum},
                            {"median_difference_s", t.robot_seconds.median_difference},
                            {"p_value", t.robot_seconds.p_value}}}});
  }
  j["skipped"] = comparison.skipped;
  return j;
}

ComparisonFiles write_comparison_files(const PlannerComparison& comparison,
                                       const std::string& out_dir) {
  const std::filesystem::path out(out_dir);
  ComparisonFiles files{(out / "planners.json").string(), (out / "planners.md").string()};
  experiments::write_file_atomically(files.json, to_json(comparison).dump(1) + "\n");
  experiments::write_file_atomically(files.markdown, markdown_tables(comparison));
  return files;
}

}  // namespace curious::evaluation
