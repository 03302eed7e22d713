// The study file: what it says becomes a grid of named runs; every mistake is one line
// naming the file, the line and the key, before anything runs.
#include "study/study_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error_of.h"
#include "spec/spec_node.h"
#include "study/study_plan.h"

namespace curious::study {
namespace {
using testing_support::error_of;

Study read(const std::string& text) { return read_study_text(text, "s.yaml"); }

std::string error(const std::string& text) {
  return error_of<spec::SpecError>([&] { read(text); });
}

std::vector<std::string> names(const std::vector<PlannedRun>& runs) {
  std::vector<std::string> out;
  for (const auto& run : runs) out.push_back(run.name);
  return out;
}

TEST(StudyFile, AGridOfAxesTimesSeedsWithTheShorthands) {
  const Study study = read(
      "name: tiny\nexperiment: single-arm\nseeds: 3-4\naxes:\n  explorer: [curious, random]\n"
      "  agents.*.k: [2n, 16]\nset:\n  transitions: 30\n");
  EXPECT_EQ(study.seeds, (std::vector<std::uint64_t>{3, 4}));
  ASSERT_EQ(study.axes.size(), 2u);
  EXPECT_EQ(study.axes[0].key, "explorer.kind");
  const auto runs = plan_runs(study);
  EXPECT_EQ(names(runs), (std::vector<std::string>{"curious-k_2n-seed3", "curious-k_2n-seed4",
                                                   "curious-k_16-seed3", "curious-k_16-seed4",
                                                   "random-k_2n-seed3", "random-k_2n-seed4",
                                                   "random-k_16-seed3", "random-k_16-seed4"}));
  // The study's set first, then the axes, then the seed: later ones win.
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"transitions", "30"}, {"explorer.kind", "random"}, {"agents.*.k", "16"}, {"seed", "4"}};
  std::vector<std::pair<std::string, std::string>> got;
  for (const Setting& s : runs.back().set) got.emplace_back(s.key, s.value);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(runs.back().spec.experiment, "single-arm");
}

TEST(StudyFile, CasesAreNamedSetsEachWithItsOwnSettings) {
  const Study study = read(
      "name: c\nexperiment: single-arm\nseeds: [1, 2]\nset: {transitions: 4000}\ncases:\n"
      "  - name: curious\n    set: {explorer: curious}\n"
      "  - name: least-tried\n    set: {explorer: least-tried, transitions: 20000, "
      "until_covered: true}\n");
  const auto runs = plan_runs(study);
  EXPECT_EQ(names(runs), (std::vector<std::string>{"curious-seed1", "curious-seed2",
                                                   "least-tried-seed1", "least-tried-seed2"}));
  ASSERT_EQ(runs[2].set.size(), 5u);
  EXPECT_EQ(runs[2].set[2].key, "transitions");
  EXPECT_EQ(runs[2].set[2].value, "20000");
  EXPECT_EQ(runs[0].set.size(), 3u);
}

TEST(StudyFile, ACaseMayGiveItsOwnSeeds) {
  const Study study = read(
      "name: c\nexperiment: table\nseeds: 1-3\ncases:\n"
      "  - name: curious\n"
      "  - name: mixed\n    seeds: [2]\n    set: {agents.torso.explorer.kind: random}\n");
  const auto runs = plan_runs(study);
  EXPECT_EQ(names(runs), (std::vector<std::string>{"curious-seed1", "curious-seed2",
                                                   "curious-seed3", "mixed-seed2"}));
  EXPECT_EQ(runs.back().seed, 2u);
  EXPECT_EQ(runs.back().set.back().value, "2");
  // Written out, the case keeps its seeds.
  EXPECT_EQ(names(plan_runs(read_study_text(study_to_yaml(study), "again.yaml"))), names(runs));
  EXPECT_NE(error("name: c\nexperiment: table\nseeds: [1]\ncases:\n  - name: a\n    seeds: []\n")
                .find("key 'cases.0.seeds': an empty seed list"),
            std::string::npos);
}

TEST(StudyFile, AnAxisOfOneAgentsExplorerIsNamedByTheAgent) {
  const Study study = read(
      "name: m\nexperiment: table\nseeds: [1]\naxes:\n  agents.torso.explorer.kind: [curious, "
      "random]\n  agents.*.explorer.kind: [least-tried]\n");
  EXPECT_EQ(names(plan_runs(study)),
            (std::vector<std::string>{"torso_curious-all_least-tried-seed1",
                                      "torso_random-all_least-tried-seed1"}));
}

TEST(StudyFile, AnExperimentAxisChoosesTheSpec) {
  const Study study = read("name: e\nseeds: [1]\naxes:\n  experiment: [single-arm, table]\n");
  const auto runs = plan_runs(study);
  EXPECT_EQ(names(runs), (std::vector<std::string>{"single-arm-seed1", "table-seed1"}));
  EXPECT_EQ(runs[1].spec.experiment, "table");
}

TEST(StudyFile, EachMistakeIsOneLineNamingFileLineAndKey) {
  const std::string head = "name: bad\nexperiment: single-arm\n";
  EXPECT_EQ(error(head + "seeds: [1]\ncolour: red\n"),
            "study 's.yaml' line 4: key 'colour': unknown key (known: name, spec, experiment, "
            "seeds, axes, set, cases, run, oracle, steps, after, stats)");
  EXPECT_EQ(error(head + "seeds: [1]\naxes:\n  explorer.kindd: [curious]\n"),
            "study 's.yaml' line 5: key 'axes.explorer.kindd': names no spec key (the keys are in "
            "docs/spec-format.md; or the shorthand explorer)");
  EXPECT_EQ(error(head + "seeds: [1]\nset:\n  reactive.dampingg: 3\n"),
            "study 's.yaml' line 5: key 'set.reactive.dampingg': names no spec key (the keys are "
            "in docs/spec-format.md; or the shorthand explorer)");
  EXPECT_EQ(error(head + "seeds: []\n"),
            "study 's.yaml' line 3: key 'seeds': an empty seed list: a study needs at least one "
            "seed");
  EXPECT_EQ(error("name: bad\nspec: nowhere/spec.yaml\nseeds: [1]\n"),
            "study 's.yaml' line 2: key 'spec': no spec file '" +
                (std::filesystem::current_path() / "nowhere/spec.yaml").string() + "'");
  EXPECT_NE(error("name: bad\nexperiment: no-such\nseeds: [1]\n").find("key 'experiment'"),
            std::string::npos);
  EXPECT_NE(error("name: bad\nseeds: [1]\n").find("required: spec"), std::string::npos);
  EXPECT_NE(error(head).find("key 'seeds': required"), std::string::npos);
  EXPECT_NE(error(head + "seeds: 5-2\n").find("runs backwards"), std::string::npos);
  EXPECT_NE(error(head + "seeds: [1, 1]\n").find("seed 1 given twice"), std::string::npos);
  EXPECT_NE(error(head + "seeds: [1]\nset: {seed: 3}\n").find("comes from seeds"),
            std::string::npos);
  EXPECT_NE(error(head + "seeds: [1]\naxes: {explorer: []}\n").find("one or more values"),
            std::string::npos);
  EXPECT_NE(error(head + "seeds: [1]\nsteps:\n  - dance: {}\n").find("unknown step"),
            std::string::npos);
  EXPECT_EQ(error(head + "seeds: [1]\nsteps:\n  - plan: {trial: 3}\n"),
            "study 's.yaml' line 5: key 'steps.0.plan.trial': unknown key (known: trials, planner, "
            "seed, agent, goal, scene, disturb, off-plan-cost, hold-obstacles, target, tolerance, "
            "belief, min-distance)");
  EXPECT_NE(error(head + "seeds: [1]\nstats:\n  - script: no_such.py\n").find("no script"),
            std::string::npos);
  EXPECT_NE(error(head + "seeds: [1]\ncases:\n  - set: {}\n").find("needs a name"),
            std::string::npos);
  EXPECT_EQ(error_of<spec::SpecError>([] { read_study_file("/no/such/study.yaml"); }),
            "study '/no/such/study.yaml' does not exist");
}

TEST(StudyFile, ARunCanBeACommandInsteadOfAnExploration) {
  const Study study = read(
      "name: soak\nseeds: 11-12\naxes:\n  experiment: [single-arm, table]\n"
      "run:\n  check-safety: {attractors: 20}\n");
  ASSERT_TRUE(study.run.has_value());
  EXPECT_EQ(study.run->command, StepCommand::kCheckSafety);
  EXPECT_EQ(study.run->name, "check-safety");
  ASSERT_EQ(study.run->options.size(), 1u);
  EXPECT_EQ(study.run->options[0].value, "20");
  const auto runs = plan_runs(study);
  EXPECT_EQ(names(runs), (std::vector<std::string>{"single-arm-seed11", "single-arm-seed12",
                                                   "table-seed11", "table-seed12"}));
  EXPECT_EQ(runs[3].seed, 12u);
  const Study again = read_study_text(study_to_yaml(study), "copy.yaml");
  ASSERT_TRUE(again.run.has_value());
  EXPECT_EQ(again.run->options[0].key, "attractors");
  EXPECT_FALSE(read("name: e\nexperiment: single-arm\nseeds: [1]\n").run.has_value());
}

TEST(StudyFile, ARunCommandsMistakesAreOneLineEach) {
  const std::string head = "name: bad\nexperiment: single-arm\nseeds: [1]\n";
  EXPECT_EQ(error(head + "run:\n  check-safety: {attractor: 20}\n"),
            "study 's.yaml' line 5: key 'run.check-safety.attractor': unknown key (known: "
            "attractors, seed)");
  EXPECT_EQ(error(head + "run:\n  check-safety: {seed: 3}\n"),
            "study 's.yaml' line 5: key 'run.check-safety.seed': the runs' seed comes from seeds:, "
            "not from here");
  EXPECT_EQ(error(head + "run:\n  plan: {trials: 3}\n"),
            "study 's.yaml' line 5: key 'run.plan': unknown run command (known: check-safety)");
  EXPECT_NE(
      error(head + "run:\n  check-safety: {attractors: 0}\n").find("run.check-safety.attractors"),
      std::string::npos);
  EXPECT_EQ(error(head + "run:\n  check-safety: {}\nsteps:\n  - plan: {}\n"),
            "study 's.yaml' line 7: key 'steps': a study whose runs are check-safety (run:) "
            "explores nothing, so it has no steps");
  EXPECT_NE(error(head + "run:\n  check-safety: {}\nafter:\n  - compare-planners: {}\n")
                .find("key 'after': a study whose runs are check-safety"),
            std::string::npos);
}

TEST(StudyPlan, AfterGroupsHoldEverySeedOfEachValueOfTheirAxes) {
  const Study study = read(
      "name: p\nseeds: 1-3\naxes:\n  experiment: [table, moving-box]\n  explorer: [curious, "
      "random]\nafter:\n  - compare-planners: {trials: 100, off-plan-costs: '0.3,1,3,10'}\n"
      "    group_by: [experiment]\n  - name: all\n    compare-planners: {seed: 2}\n"
      "  - name: by-both\n    group_by: [explorer, experiment]\n    compare-planners: {}\n");
  ASSERT_EQ(study.after.size(), 3u);
  EXPECT_EQ(study.after[0].step.name, "compare-planners");
  EXPECT_EQ(study.after[0].group_by, (std::vector<std::string>{"experiment"}));
  EXPECT_EQ(study.after[2].group_by, (std::vector<std::string>{"explorer.kind", "experiment"}));
  const auto groups = plan_after_groups(study, plan_runs(study));
  std::vector<std::string> group_names;
  for (const AfterGroup& g : groups) group_names.push_back(g.name);
  EXPECT_EQ(group_names,
            (std::vector<std::string>{"compare-planners-table", "compare-planners-moving-box",
                                      "all", "by-both-curious-table", "by-both-random-table",
                                      "by-both-curious-moving-box", "by-both-random-moving-box"}));
  EXPECT_EQ(groups[0].runs, (std::vector<std::string>{"table-curious-seed1", "table-curious-seed2",
                                                      "table-curious-seed3", "table-random-seed1",
                                                      "table-random-seed2", "table-random-seed3"}));
  EXPECT_EQ(groups[2].runs.size(), 12u);
  EXPECT_EQ(groups[0].after, &study.after[0]);
  EXPECT_EQ(groups[6].runs,
            (std::vector<std::string>{"moving-box-random-seed1", "moving-box-random-seed2",
                                      "moving-box-random-seed3"}));
  // Written out, the entries read back with their names, groups and options.
  const Study again = read_study_text(study_to_yaml(study), "copy.yaml");
  ASSERT_EQ(again.after.size(), 3u);
  EXPECT_EQ(again.after[2].group_by, study.after[2].group_by);
  EXPECT_EQ(again.after[1].step.name, "all");
  EXPECT_EQ(again.after[0].step.options[1].value, "0.3,1,3,10");
}

TEST(StudyPlan, AfterGroupsByCase) {
  const Study study = read(
      "name: c\nexperiment: single-arm\nseeds: [1, 2]\ncases:\n  - name: a\n  - name: b\n"
      "after:\n  - compare-planners: {}\n    group_by: [case]\n");
  const auto groups = plan_after_groups(study, plan_runs(study));
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[1].name, "compare-planners-b");
  EXPECT_EQ(groups[1].runs, (std::vector<std::string>{"b-seed1", "b-seed2"}));
}

TEST(StudyFile, AfterMistakesAreOneLineEach) {
  const std::string head = "name: bad\nseeds: [1]\naxes:\n  experiment: [table]\nafter:\n";
  EXPECT_EQ(error(head + "  - compare-planners: {trial: 3}\n"),
            "study 's.yaml' line 6: key 'after.0.compare-planners.trial': unknown key (known: "
            "trials, agent, off-plan-costs, seed, planners, belief, min-distance, tolerance)");
  EXPECT_EQ(error(head + "  - compare-planners: {}\n    group_by: [explorer]\n"),
            "study 's.yaml' line 7: key 'after.0.group_by.0': names no axis of this study (its "
            "axes: experiment)");
  EXPECT_NE(error(head + "  - compare-planners: {}\n    group_by: [case]\n").find("names no axis"),
            std::string::npos);
  EXPECT_EQ(error(head + "  - plan: {}\n"),
            "study 's.yaml' line 6: key 'after.0.plan': unknown after command (known: "
            "compare-planners, accuracy)");
  EXPECT_NE(error(head + "  - group_by: [experiment]\n").find("needs a command"),
            std::string::npos);
  EXPECT_NE(error(head + "  - compare-planners: {}\n  - compare-planners: {}\n")
                .find("after 'compare-planners' given twice"),
            std::string::npos);
  EXPECT_NE(error(head + "  - compare-planners: {off-plan-costs: '0.3,0'}\n")
                .find("expected costs in (0, 100] separated by commas, got '0'"),
            std::string::npos);
  EXPECT_NE(error(head + "  - compare-planners: {off-plan-costs: 'x'}\n").find("got 'x'"),
            std::string::npos);
  EXPECT_NE(error(head + "  - compare-planners: {}\n    group_by: [experiment, experiment]\n")
                .find("given twice"),
            std::string::npos);
}

// The study's oracle (issue 29): one per value of its group_by axes, its world the
// group's, each run's missing information judged against its own world's.
const char* kOracleStudy =
    "name: acc\nexperiment: single-arm\nseeds: 1-2\naxes:\n  imperfection: [1, 3]\n"
    "  explorer: [curious, pig]\nset:\n  transitions: 30\noracle:\n  repeats: 20\n"
    "  seed: 4\n  group_by: [imperfection]\nsteps:\n  - missing-information: {every: 10}\n"
    "after:\n  - accuracy: {levels: '0.5,0.1'}\n";

TEST(StudyPlan, AnOraclePerValueOfItsAxesServesThatValuesRuns) {
  const Study study = read(kOracleStudy);
  ASSERT_TRUE(study.oracle.has_value());
  EXPECT_EQ(study.oracle->group_by, (std::vector<std::string>{"imperfection"}));
  EXPECT_EQ(oracle_option(*study.oracle, "repeats", "?"), "20");
  EXPECT_EQ(oracle_option(*study.oracle, "start-attempts", "5"), "5");
  ASSERT_EQ(study.steps.size(), 1u);
  EXPECT_EQ(study.steps[0].command, StepCommand::kMissingInformation);
  const auto runs = plan_runs(study);
  const auto oracles = plan_oracles(study, runs);
  ASSERT_EQ(oracles.size(), 2u);
  EXPECT_EQ(oracles[0].name, "oracle-imperfection_1");
  EXPECT_EQ(oracles[1].name, "oracle-imperfection_3");
  EXPECT_EQ(oracles[1].runs, (std::vector<std::string>{
                                 "imperfection_3-curious-seed1", "imperfection_3-curious-seed2",
                                 "imperfection_3-pig-seed1", "imperfection_3-pig-seed2"}));
  ASSERT_EQ(oracles[1].set.size(), 1u);
  EXPECT_EQ(oracles[1].set[0].key, "imperfection");
  EXPECT_EQ(oracles[1].set[0].value, "3");
  EXPECT_EQ(oracle_of(oracles, "imperfection_1-pig-seed2")->name, "oracle-imperfection_1");
  EXPECT_EQ(oracle_of(oracles, "nowhere"), nullptr);
  EXPECT_NO_THROW(check_oracle_worlds(study, runs, oracles, ""));
  // Written out and read back, the study keeps its oracle.
  const Study again = read_study_text(study_to_yaml(study), "copy.yaml");
  ASSERT_TRUE(again.oracle.has_value());
  EXPECT_EQ(plan_oracles(again, plan_runs(again))[1].set[0].value, "3");
  EXPECT_EQ(oracle_option(*again.oracle, "seed", "?"), "4");
  EXPECT_EQ(again.after[0].step.command, StepCommand::kAccuracy);
}

TEST(StudyPlan, ARunOfAnotherWorldThanItsOraclesIsRefusedBeforeAnythingRuns) {
  // Not grouped by imperfection: the one oracle is of imperfection 1 (the spec's), and
  // the runs at 3 are of another world.
  std::string text = kOracleStudy;
  text.replace(text.find("  group_by: [imperfection]\n"), 27, "");
  const Study study = read(text);
  const auto runs = plan_runs(study);
  const auto oracles = plan_oracles(study, runs);
  ASSERT_EQ(oracles.size(), 1u);
  EXPECT_EQ(oracles[0].name, "oracle");
  const std::string message =
      error_of<spec::SpecError>([&] { check_oracle_worlds(study, runs, oracles, ""); });
  EXPECT_NE(message.find("study 's.yaml': run 'imperfection_3-curious-seed1' is not of the world "
                         "of oracle 'oracle': imperfection"),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(StudyFile, OracleMistakesAreOneLineEach) {
  const std::string head = "name: bad\nexperiment: single-arm\nseeds: [1]\n";
  const std::string step = "steps:\n  - missing-information: {every: 5}\n";
  EXPECT_EQ(error(head + "oracle: {repeat: 20}\n" + step),
            "study 's.yaml' line 4: key 'oracle.repeat': unknown key (known: group_by, set, "
            "repeats, seed, reference-transitions, start-attempts, agent)");
  EXPECT_NE(error(head + "oracle: {repeats: 0}\n" + step).find("key 'oracle.repeats'"),
            std::string::npos);
  EXPECT_NE(error(head + "oracle: {group_by: [imperfection]}\n" + step)
                .find("key 'oracle.group_by.0': names no axis of this study"),
            std::string::npos);
  EXPECT_NE(error(head + "oracle: {set: {seed: 3}}\n" + step).find("key 'oracle.set.seed'"),
            std::string::npos);
  EXPECT_NE(error(head + "oracle: {set: {imperfectionn: 3}}\n" + step)
                .find("key 'oracle.set.imperfectionn': names no spec key"),
            std::string::npos);
  EXPECT_NE(error(head + step)
                .find("key 'steps': a missing-information step needs the study's "
                      "oracle:"),
            std::string::npos);
  EXPECT_NE(error(head + "oracle: {}\nsteps:\n  - missing-information: {evry: 5}\n")
                .find("key 'steps.0.missing-information.evry': unknown key (known: every)"),
            std::string::npos);
  EXPECT_NE(error(head + "after:\n  - accuracy: {}\n")
                .find("accuracy reads each run's missing-information.csv"),
            std::string::npos);
  EXPECT_NE(error(head + "oracle: {}\n" + step + "after:\n  - accuracy: {levels: '0.5,1'}\n")
                .find("expected shares in (0, 1) separated by commas, got '1'"),
            std::string::npos);
  EXPECT_NE(error(head + "oracle: {}\nrun:\n  check-safety: {attractors: 3}\n")
                .find("key 'oracle': a study whose runs are check-safety"),
            std::string::npos);
}

TEST(StudyFile, ValuesTheSpecRefusesFailBeforeAnythingRuns) {
  const Study study = read(
      "name: v\nexperiment: single-arm\nseeds: [1, 2]\naxes:\n  explorer: "
      "[curious, greedy]\n");
  const std::string message =
      error_of<spec::SpecError>([&] { check_runs_against_specs(study, plan_runs(study), ""); });
  EXPECT_NE(message.find("study 's.yaml': run 'greedy-seed1': spec '"), std::string::npos)
      << message;
  EXPECT_NE(message.find("key 'explorer.kind'"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(StudyFile, WrittenOutItReadsBackAsTheSameStudy) {
  const Study study = read(
      "name: w\nexperiment: single-arm\nseeds: 1-3\naxes: {explorer: [curious, random]}\n"
      "cases:\n  - name: fine\n    set: {agents.right_arm.lattice: [0.2, 0.4, 0.6, 0.8]}\n"
      "  - name: coarse\nsteps:\n  - plan: {trials: 3, hold-obstacles: yes}\n  - plan: {planner: "
      "graph}\nstats:\n  - script: study_stats.py\n    args: [single-arm, '{run_dirs}']\n");
  const Study again = read_study_text(study_to_yaml(study), "copy.yaml");
  EXPECT_EQ(names(plan_runs(again)), names(plan_runs(study)));
  EXPECT_EQ(plan_runs(again)[0].set[0].value, "[0.2, 0.4, 0.6, 0.8]");
  ASSERT_EQ(again.steps.size(), 2u);
  EXPECT_EQ(again.steps[1].name, "plan-2");
  EXPECT_EQ(again.steps[0].options[1].value, "true");
  ASSERT_EQ(again.stats.size(), 1u);
  EXPECT_EQ(again.stats[0].name, "study_stats");
  EXPECT_EQ(again.stats[0].args, (std::vector<std::string>{"single-arm", "{run_dirs}"}));
}

TEST(StudyFile, ARelativeSpecIsTheStudyFilesNeighbour) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "study_rel";
  std::filesystem::create_directories(dir / "studies");
  std::filesystem::copy_file(std::string(CURIOUS_SOURCE_DIR) + "/experiments/icub-single-arm.yaml",
                             dir / "x.yaml", std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "studies" / "s.yaml") << "name: r\nspec: ../x.yaml\nseeds: [1]\n";
  const Study study = read_study_file((dir / "studies" / "s.yaml").string());
  EXPECT_EQ(study.spec.path, (dir / "x.yaml").lexically_normal().string());
}

TEST(StudyPlan, OnlyPicksRunsByGlobAndTheManifestQuotesEveryPath) {
  const Study study =
      read("name: g\nexperiment: single-arm\nseeds: 1-3\naxes: {explorer: [curious, random]}\n");
  EXPECT_EQ(names(select_runs(plan_runs(study), "random-*")),
            (std::vector<std::string>{"random-seed1", "random-seed2", "random-seed3"}));
  EXPECT_EQ(select_runs(plan_runs(study), "").size(), 6u);
  EXPECT_TRUE(select_runs(plan_runs(study), "nothing*").empty());
  const StudyLayout layout{"/tmp/it's here"};
  EXPECT_EQ(manifest_line(layout, "curious-seed1", "/bin/curious", ""),
            "'/bin/curious' study-run '/tmp/it'\\''s here' 'curious-seed1' "
            ">'/tmp/it'\\''s here/logs/curious-seed1.out' "
            "2>'/tmp/it'\\''s here/logs/curious-seed1.err'");
  const std::string sbatch = sbatch_script(study, layout, 6);
  EXPECT_NE(sbatch.find("#SBATCH --array=1-6\n"), std::string::npos);
  EXPECT_NE(sbatch.find("#SBATCH --output=/tmp/it's here/logs/slurm-%A_%a.out\n"),
            std::string::npos);
  EXPECT_NE(
      sbatch.find("sed -n \"${SLURM_ARRAY_TASK_ID}p\" '/tmp/it'\\''s here/manifest.txt' | bash"),
      std::string::npos);
}

}  // namespace
}  // namespace curious::study
