#include "study/study_plan.h"

#include <fnmatch.h>

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "evaluation/oracle_world.h"
#include "spec/experiment_spec.h"
#include "spec/spec_node.h"

namespace curious::study {
namespace {

constexpr const char* kExperimentAxis = "experiment";

std::string name_part(const std::string& value) {
  std::string out = value;
  for (char& c : out) {
    const bool plain =
        std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' || c == '-';
    if (!plain) c = '_';
  }
  return out;
}

std::string axis_part(const Axis& axis, const std::string& value) {
  if (axis.key == "explorer.kind" || axis.key == kExperimentAxis) return name_part(value);
  // An agent's own explorer (agents.torso.explorer.kind) is named by the agent, whose
  // explorer it is: torso_random, not kind_random; every agent's (agents.*): all_random.
  const std::string own = ".explorer.kind";
  if (axis.key.starts_with("agents.") && axis.key.ends_with(own)) {
    const std::string agent = axis.key.substr(7, axis.key.size() - 7 - own.size());
    if (!agent.empty() && agent.find('.') == std::string::npos) {
      return (agent == "*" ? "all" : name_part(agent)) + "_" + name_part(value);
    }
  }
  const auto dot = axis.key.rfind('.');
  const std::string leaf = dot == std::string::npos ? axis.key : axis.key.substr(dot + 1);
  return leaf + "_" + name_part(value);
}

// One combination of the grid before seeds: its name's parts, its spec and its settings.
struct Combination {
  std::vector<std::string> parts;
  std::vector<std::pair<std::string, std::string>> coordinates;
  SpecSource spec;
  std::vector<Setting> set;
  std::vector<std::uint64_t> seeds;
};

std::vector<Combination> combinations(const Study& study) {
  std::vector<Combination> out;
  if (study.cases.empty()) {
    out.push_back({{}, {}, study.spec, study.set, study.seeds});
  } else {
    for (const Case& c : study.cases) {
      Combination combination{{c.name},
                              {{"case", c.name}},
                              c.spec.given() ? c.spec : study.spec,
                              study.set,
                              c.seeds.empty() ? study.seeds : c.seeds};
      combination.set.insert(combination.set.end(), c.set.begin(), c.set.end());
      out.push_back(combination);
    }
  }
  for (const Axis& axis : study.axes) {
    std::vector<Combination> next;
    for (const Combination& before : out) {
      for (const std::string& value : axis.values) {
        Combination combination = before;
        combination.parts.push_back(axis_part(axis, value));
        combination.coordinates.emplace_back(axis.key, combination.parts.back());
        if (axis.key == kExperimentAxis) {
          combination.spec = {"", value};
        } else {
          combination.set.push_back({axis.key, value});
        }
        next.push_back(combination);
      }
    }
    out = next;
  }
  return out;
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (const auto& part : parts) out += (out.empty() ? "" : separator) + part;
  return out;
}

}  // namespace

std::vector<PlannedRun> plan_runs(const Study& study) {
  std::vector<PlannedRun> runs;
  std::set<std::string> names;
  for (const Combination& combination : combinations(study)) {
    for (std::uint64_t seed : combination.seeds) {
      PlannedRun run;
      std::vector<std::string> parts = combination.parts;
      parts.push_back("seed" + std::to_string(seed));
      run.name = join(parts, "-");
      run.spec = combination.spec;
      run.set = combination.set;
      run.set.push_back({"seed", std::to_string(seed)});
      run.coordinates = combination.coordinates;
      run.seed = seed;
      if (!names.insert(run.name).second) {
        throw spec::SpecError("study '" + study.file + "': two runs would be named '" + run.name +
                              "' (values that differ only in characters a name cannot hold)");
      }
      runs.push_back(run);
    }
  }
  return runs;
}

std::vector<AfterGroup> plan_after_groups(const Study& study, const std::vector<PlannedRun>& runs) {
  std::vector<AfterGroup> groups;
  std::set<std::string> names;
  for (const After& after : study.after) {
    std::map<std::string, size_t> index;  // a group's name -> its place in groups
    for (const PlannedRun& run : runs) {
      std::vector<std::string> parts = {after.step.name};
      for (const std::string& key : after.group_by) {
        for (const auto& [axis, part] : run.coordinates) {
          if (axis == key) parts.push_back(part);
        }
      }
      const std::string name = join(parts, "-");
      if (!index.contains(name)) {
        if (!names.insert(name).second) {
          throw spec::SpecError("study '" + study.file + "': two after groups would be named '" +
                                name + "' (name: tells the entries apart)");
        }
        index[name] = groups.size();
        groups.push_back({name, &after, {}});
      }
      groups[index[name]].runs.push_back(run.name);
    }
  }
  return groups;
}

std::vector<PlannedOracle> plan_oracles(const Study& study, const std::vector<PlannedRun>& runs) {
  std::vector<PlannedOracle> oracles;
  if (!study.oracle) return oracles;
  std::set<std::string> run_names;
  for (const PlannedRun& run : runs) run_names.insert(run.name);
  std::map<std::string, size_t> index;  // an oracle's name -> its place in oracles
  for (const PlannedRun& run : runs) {
    std::vector<std::string> parts = {"oracle"};
    std::vector<Setting> set;
    for (const std::string& key : study.oracle->group_by) {
      for (const auto& [axis, part] : run.coordinates) {
        if (axis == key) parts.push_back(part);
      }
      if (key == "case") {
        for (const Case& c : study.cases) {
          if (run.coordinates.front().second == c.name)
            set.insert(set.end(), c.set.begin(), c.set.end());
        }
        continue;
      }
      if (key == kExperimentAxis) continue;  // its spec is the run's
      // The axis's value is the run's own setting of that key (the last one: axes win).
      for (const Setting& s : run.set) {
        if (s.key == key) {
          std::erase_if(set, [&](const Setting& t) { return t.key == key; });
          set.push_back(s);
        }
      }
    }
    const std::string name = join(parts, "-");
    if (!index.contains(name)) {
      if (run_names.contains(name)) {
        throw spec::SpecError("study '" + study.file + "': oracle '" + name +
                              "' would share a run's name (rename the case)");
      }
      set.insert(set.end(), study.oracle->set.begin(), study.oracle->set.end());
      index[name] = oracles.size();
      oracles.push_back({name, run.spec, set, {}});
    }
    oracles[index[name]].runs.push_back(run.name);
  }
  return oracles;
}

const PlannedOracle* oracle_of(const std::vector<PlannedOracle>& oracles, const std::string& run) {
  for (const PlannedOracle& oracle : oracles) {
    if (std::find(oracle.runs.begin(), oracle.runs.end(), run) != oracle.runs.end()) return &oracle;
  }
  return nullptr;
}

std::string oracle_option(const Oracle& oracle, const std::string& name,
                          const std::string& fallback) {
  for (const Setting& s : oracle.options) {
    if (s.key == name) return s.value;
  }
  return fallback;
}

namespace {

spec::ExperimentSpec load_spec(const SpecSource& source, const std::vector<Setting>& set,
                               const std::string& robots_dir) {
  const std::string path =
      source.path.empty() ? spec::shipped_spec_by_name(source.experiment) : source.path;
  spec::SpecOverrides overrides{.set = {}, .robots_dir = robots_dir};
  for (const Setting& s : set) overrides.set.emplace_back(s.key, s.value);
  return spec::load_experiment_spec(path, overrides);
}

}  // namespace

void check_oracle_worlds(const Study& study, const std::vector<PlannedRun>& runs,
                         const std::vector<PlannedOracle>& oracles, const std::string& robots_dir) {
  const std::string first_seed = std::to_string(study.seeds.front());
  for (const PlannedOracle& oracle : oracles) {
    std::vector<Setting> set = oracle.set;
    // As `curious oracle` reads it: the spec's seed is the oracle's.
    set.push_back({"seed", oracle_option(*study.oracle, "seed", "1")});
    spec::ExperimentSpec world;
    try {
      world = load_spec(oracle.spec, set, robots_dir);
    } catch (const std::exception& e) {
      throw spec::SpecError("study '" + study.file + "': oracle '" + oracle.name +
                            "': " + e.what());
    }
    for (const PlannedRun& run : runs) {
      if (run.set.back().value != first_seed) continue;
      if (std::find(oracle.runs.begin(), oracle.runs.end(), run.name) == oracle.runs.end()) {
        continue;
      }
      const std::string differs =
          evaluation::world_difference(world, load_spec(run.spec, run.set, robots_dir));
      if (!differs.empty()) {
        throw spec::SpecError("study '" + study.file + "': run '" + run.name +
                              "' is not of the world of oracle '" + oracle.name + "': " + differs +
                              " (group the oracle by that axis, or give it in oracle.set)");
      }
    }
  }
}

void check_runs_against_specs(const Study& study, const std::vector<PlannedRun>& runs,
                              const std::string& robots_dir) {
  const std::string first_seed = std::to_string(study.seeds.front());
  for (const PlannedRun& run : runs) {
    if (run.set.back().value != first_seed) continue;
    try {
      const std::string path =
          run.spec.path.empty() ? spec::shipped_spec_by_name(run.spec.experiment) : run.spec.path;
      spec::SpecOverrides overrides{.set = {}, .robots_dir = robots_dir};
      for (const Setting& s : run.set) overrides.set.emplace_back(s.key, s.value);
      spec::load_experiment_spec(path, overrides);
    } catch (const std::exception& e) {
      throw spec::SpecError("study '" + study.file + "': run '" + run.name + "': " + e.what());
    }
  }
}

std::vector<PlannedRun> select_runs(const std::vector<PlannedRun>& runs,
                                    const std::string& pattern) {
  if (pattern.empty()) return runs;
  std::vector<PlannedRun> out;
  for (const PlannedRun& run : runs) {
    if (fnmatch(pattern.c_str(), run.name.c_str(), 0) == 0) out.push_back(run);
  }
  return out;
}

const PlannedRun& find_run(const Study& study, const std::vector<PlannedRun>& runs,
                           const std::string& name) {
  for (const PlannedRun& run : runs) {
    if (run.name == name) return run;
  }
  throw std::invalid_argument("study '" + study.file + "' has no run '" + name + "'");
}

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

bool is_run_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." &&
         name.find_first_of(std::string("/\0", 2)) == std::string::npos;
}

std::string manifest_line(const StudyLayout& layout, const std::string& name,
                          const std::string& curious_binary, const std::string& robots_dir) {
  std::string line = shell_quote(curious_binary);
  if (!robots_dir.empty()) line += " --robots " + shell_quote(robots_dir);
  line += " study-run " + shell_quote(layout.dir) + " " + shell_quote(name);
  line +=
      " >" + shell_quote(layout.log(name, "out")) + " 2>" + shell_quote(layout.log(name, "err"));
  return line;
}

std::string sbatch_script(const Study& study, const StudyLayout& layout, int tasks) {
  std::string text;
  text += "#!/usr/bin/env bash\n";
  text += "# The study '" + study.name + "' as a Slurm job array, one task per line of\n";
  text += "# manifest.txt; written by curious study. A task may run again: its run continues.\n";
  text += "#SBATCH --job-name=curious-" + study.name + "\n";
  text += "#SBATCH --array=1-" + std::to_string(tasks) + "\n";
  text += "#SBATCH --cpus-per-task=1\n";
  text += "#SBATCH --output=" + layout.logs() + "/slurm-%A_%a.out\n";
  text += "set -euo pipefail\n";
  text += ": \"${SLURM_ARRAY_TASK_ID:?run this through sbatch --array}\"\n";
  text += "sed -n \"${SLURM_ARRAY_TASK_ID}p\" " + shell_quote(layout.manifest()) + " | bash\n";
  return text;
}

}  // namespace curious::study
