#include "study/study_file.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "common/parse_number.h"
#include "spec/experiment_spec.h"
#include "spec/spec_keys.h"
#include "spec/spec_node.h"

namespace curious::study {
namespace {
namespace fs = std::filesystem;
using spec::SpecNode;

constexpr const char* kKind = "study";
// The study's shorthands: `explorer` is the explorer's kind; `experiment` (an axis) is the
// shipped spec; `seed` comes from `seeds` alone.
constexpr const char* kExplorerShorthand = "explorer";
constexpr const char* kExplorerKey = "explorer.kind";
constexpr const char* kExperimentAxis = "experiment";

// What an option of a step takes: checked here so that a typo fails before hours of
// exploring, not after.
enum class OptionType { kCount, kSeed, kNumber, kCostList, kFractionList, kText, kFlag };

struct StepOption {
  const char* name;
  OptionType type;
};

struct StepDescription {
  StepCommand command;
  const char* name;
  std::vector<StepOption> options;
};

const std::vector<StepDescription>& step_descriptions() {
  static const std::vector<StepDescription> steps = {
      {StepCommand::kPlan,
       "plan",
       {{"trials", OptionType::kCount},
        {"planner", OptionType::kText},
        {"seed", OptionType::kSeed},
        {"agent", OptionType::kText},
        {"goal", OptionType::kText},
        {"scene", OptionType::kText},
        {"disturb", OptionType::kText},
        {"off-plan-cost", OptionType::kNumber},
        {"hold-obstacles", OptionType::kFlag},
        {"target", OptionType::kText},
        {"tolerance", OptionType::kNumber},
        {"belief", OptionType::kText},
        {"min-distance", OptionType::kNumber}}},
      {StepCommand::kComparePlanners,
       "compare-planners",
       {{"trials", OptionType::kCount},
        {"agent", OptionType::kText},
        {"off-plan-costs", OptionType::kCostList},
        {"seed", OptionType::kSeed},
        {"planners", OptionType::kText},
        {"belief", OptionType::kText},
        {"min-distance", OptionType::kNumber},
        {"tolerance", OptionType::kNumber}}},
      {StepCommand::kCheckSafety,
       "check-safety",
       {{"attractors", OptionType::kCount}, {"seed", OptionType::kSeed}}},
      {StepCommand::kMissingInformation, "missing-information", {{"every", OptionType::kCount}}},
      {StepCommand::kAccuracy, "accuracy", {{"levels", OptionType::kFractionList}}},
      {StepCommand::kOracle,
       "oracle",
       {{"repeats", OptionType::kCount},
        {"seed", OptionType::kSeed},
        {"reference-transitions", OptionType::kCount},
        {"start-attempts", OptionType::kCount},
        {"agent", OptionType::kText}}},
  };
  return steps;
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "" : ", ") + word;
  return out;
}

// A value as the text `--set` takes: a scalar as written, anything else as flow YAML.
std::string value_text(const SpecNode& node) {
  if (!node.present()) node.fail("expected a value, got nothing");
  if (node.yaml().IsScalar()) return node.yaml().Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node.yaml();
  return out.c_str();
}

// Whether `key`'s dotted parts match the table's `pattern` ("agents.*.k", "events.N.name").
bool matches(const std::string& key, const std::string& pattern) {
  auto split = [](const std::string& text) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
    return parts;
  };
  const auto k = split(key), p = split(pattern);
  if (k.size() != p.size()) return false;
  for (size_t i = 0; i < k.size(); ++i) {
    const bool index = !k[i].empty() && std::all_of(k[i].begin(), k[i].end(), ::isdigit);
    if (p[i] == "*" ? k[i].empty() : p[i] == "N" ? !index : p[i] != k[i]) return false;
  }
  return true;
}

bool names_spec_key(const std::string& key) {
  const auto keys = spec::spec_keys();
  return std::any_of(keys.begin(), keys.end(),
                     [&](const spec::KeyDescription& d) { return matches(key, d.path); });
}

// A key of `axes` or `set`, shorthands resolved, checked against the spec key table.
std::string spec_key(const std::string& key, const SpecNode& at) {
  if (key == kExplorerShorthand) return kExplorerKey;
  if (key == "seed") at.fail("the runs' seed comes from seeds:, not from here");
  if (!names_spec_key(key)) {
    at.fail("names no spec key (the keys are in docs/spec-format.md; or the shorthand explorer)");
  }
  return key;
}

std::vector<Setting> read_settings(const SpecNode& node) {
  std::vector<Setting> settings;
  for (const auto& [key, value] : node.entries()) {
    settings.push_back({spec_key(key, value), value_text(value)});
  }
  return settings;
}

// A spec file (relative to the study file's folder) or a shipped spec's name; both checked
// to exist. Neither given: an empty source. The path is made absolute here because the
// study directory keeps a copy of the study file, read from elsewhere by every study-run.
SpecSource read_spec_source(const SpecNode& map, const std::string& folder) {
  SpecSource source;
  const SpecNode path = map["spec"], name = map["experiment"];
  if (path.present() && name.present()) name.fail("give spec or experiment, not both");
  if (path.present()) {
    const fs::path given = path.text();
    // A study file named without a folder ("x.yaml") is in the working directory.
    const fs::path base = fs::absolute(folder.empty() ? fs::path(".") : fs::path(folder));
    source.path = (given.is_absolute() ? given : base / given).lexically_normal();
    if (!spec::is_file(source.path)) path.fail("no spec file '" + source.path + "'");
  }
  if (name.present()) {
    source.experiment = name.text();
    try {
      spec::shipped_spec_by_name(source.experiment);
    } catch (const std::invalid_argument& e) {
      name.fail(e.what());
    }
  }
  return source;
}

std::uint64_t read_seed(const SpecNode& node, const std::string& text) {
  const bool digits = !text.empty() && std::all_of(text.begin(), text.end(), ::isdigit);
  if (!digits || text.size() > 19)
    node.fail("expected a seed (a whole number >= 0), got '" + text + "'");
  return std::stoull(text);
}

// `seeds`: a list of seeds, or a range "A-B" (both included), none twice, at least one.
std::vector<std::uint64_t> read_seeds(const SpecNode& node) {
  if (!node.present()) node.fail("required: a list of seeds, or a range such as 1-10");
  std::vector<std::uint64_t> seeds;
  if (node.yaml().IsScalar()) {
    const std::string text = node.text();
    const auto dash = text.find('-');
    if (dash == std::string::npos) {
      seeds.push_back(read_seed(node, text));
    } else {
      const std::uint64_t a = read_seed(node, text.substr(0, dash));
      const std::uint64_t b = read_seed(node, text.substr(dash + 1));
      if (b < a) node.fail("the range '" + text + "' runs backwards");
      if (b - a >= 100000) node.fail("the range '" + text + "' holds too many seeds");
      for (std::uint64_t s = a; s <= b; ++s) seeds.push_back(s);
    }
  } else {
    for (const SpecNode& item : node.items()) seeds.push_back(item.seed());
  }
  if (seeds.empty()) node.fail("an empty seed list: a study needs at least one seed");
  std::set<std::uint64_t> seen;
  for (std::uint64_t s : seeds) {
    if (!seen.insert(s).second) node.fail("seed " + std::to_string(s) + " given twice");
  }
  return seeds;
}

// A name that is part of run directories' names.
std::string read_label(const SpecNode& node) {
  const std::string name = node.text();
  const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' ||
           c == '-';
  });
  if (!plain) {
    node.fail("expected a name of letters, digits, _ . + - (it names runs), got '" + name + "'");
  }
  return name;
}

std::vector<Axis> read_axes(const SpecNode& node) {
  std::vector<Axis> axes;
  for (const auto& [key, values] : node.entries()) {
    Axis axis;
    axis.line = values.yaml().Mark().line + 1;
    if (key == kExperimentAxis) {
      axis.key = kExperimentAxis;
      for (const SpecNode& item : values.items()) {
        try {
          spec::shipped_spec_by_name(item.text());
        } catch (const std::invalid_argument& e) {
          item.fail(e.what());
        }
      }
    } else {
      axis.key = spec_key(key, values);
    }
    if (!values.yaml().IsSequence() || values.items().empty()) {
      values.fail("expected a list of one or more values");
    }
    std::set<std::string> seen;
    for (const SpecNode& item : values.items()) {
      axis.values.push_back(value_text(item));
      if (!seen.insert(axis.values.back()).second) item.fail("given twice");
    }
    axes.push_back(axis);
  }
  return axes;
}

std::vector<Case> read_cases(const SpecNode& node, const std::string& folder) {
  std::vector<Case> cases;
  std::set<std::string> names;
  for (const SpecNode& item : node.items()) {
    item.expect_keys({"name", "spec", "experiment", "set", "seeds"});
    Case entry;
    if (!item["name"].present()) item.fail("a case needs a name");
    entry.name = read_label(item["name"]);
    if (!names.insert(entry.name).second)
      item["name"].fail("case '" + entry.name + "' given twice");
    entry.spec = read_spec_source(item, folder);
    entry.set = read_settings(item["set"]);
    if (item.has("seeds")) entry.seeds = read_seeds(item["seeds"]);
    cases.push_back(entry);
  }
  if (node.present() && cases.empty()) node.fail("expected a list of one or more cases");
  return cases;
}

// compare-planners' extra off-plan costs, "0.3,1,3": each in (0, 100], as it checks them.
void check_cost_list(const SpecNode& value) {
  std::stringstream in(value.text());
  int count = 0;
  for (std::string word; std::getline(in, word, ',');) {
    const std::optional<double> cost = common::parse_number(word);
    if (!cost || *cost <= 0.0 || *cost > 100.0) {
      value.fail("expected costs in (0, 100] separated by commas, got '" + word + "'");
    }
    ++count;
  }
  if (count == 0) value.fail("expected costs in (0, 100] separated by commas, got nothing");
}

// accuracy's levels, "0.5,0.1,0.01": shares of the initial missing information, each in
// (0, 1).
void check_fraction_list(const SpecNode& value) {
  std::stringstream in(value.text());
  int count = 0;
  for (std::string word; std::getline(in, word, ',');) {
    const std::optional<double> level = common::parse_number(word);
    if (!level || *level <= 0.0 || *level >= 1.0) {
      value.fail("expected shares in (0, 1) separated by commas, got '" + word + "'");
    }
    ++count;
  }
  if (count == 0) value.fail("expected shares in (0, 1) separated by commas, got nothing");
}

void check_option(const StepOption& option, const SpecNode& value) {
  switch (option.type) {
    case OptionType::kCount:
      value.integer(1, 1000000000);
      break;
    case OptionType::kSeed:
      value.seed();
      break;
    case OptionType::kNumber:
      value.number(-1e300, 1e300);
      break;
    case OptionType::kCostList:
      check_cost_list(value);
      break;
    case OptionType::kFractionList:
      check_fraction_list(value);
      break;
    case OptionType::kFlag:
      value.boolean();
      break;
    case OptionType::kText:
      value.text();
      break;
  }
}

// The description of `command` among the commands a place of the study file takes; `what`
// names the place in the message ("step", "after command", "run command").
const StepDescription& find_command(const std::string& command, const SpecNode& at,
                                    const std::vector<StepCommand>& allowed,
                                    const std::string& what) {
  std::vector<std::string> known;
  const StepDescription* found = nullptr;
  for (const auto& d : step_descriptions()) {
    if (std::find(allowed.begin(), allowed.end(), d.command) == allowed.end()) continue;
    known.push_back(d.name);
    if (command == d.name) found = &d;
  }
  if (found == nullptr) at.fail("unknown " + what + " (known: " + join(known) + ")");
  return *found;
}

// A command's options, each checked; `seed_from_runs`: the command takes the run's seed,
// so the file may not give one.
std::vector<Setting> read_options(const StepDescription& description, const SpecNode& options,
                                  bool seed_from_runs) {
  std::vector<std::string> names;
  for (const auto& option : description.options) names.push_back(option.name);
  options.expect_keys(names);
  std::vector<Setting> settings;
  for (const auto& [key, value] : options.entries()) {
    if (seed_from_runs && key == "seed") {
      value.fail("the runs' seed comes from seeds:, not from here");
    }
    for (const auto& option : description.options) {
      if (key == option.name) check_option(option, value);
    }
    const bool flag = step_option_is_flag(description.command, key);
    settings.push_back({key, flag ? (value.boolean() ? "true" : "false") : value_text(value)});
  }
  return settings;
}

const std::vector<StepCommand> kStepCommands = {StepCommand::kPlan, StepCommand::kComparePlanners,
                                                StepCommand::kCheckSafety,
                                                StepCommand::kMissingInformation};
// The commands that read several runs at once.
const std::vector<StepCommand> kAfterCommands = {StepCommand::kComparePlanners,
                                                 StepCommand::kAccuracy};
// The commands that need no model: a run can be one of them instead of an exploration.
const std::vector<StepCommand> kRunCommands = {StepCommand::kCheckSafety};

std::vector<Step> read_steps(const SpecNode& node) {
  std::vector<Step> steps;
  std::map<std::string, int> count;
  for (const SpecNode& item : node.items()) {
    const auto entries = item.entries();
    if (entries.size() != 1) {
      item.fail(
          "expected one command (plan, compare-planners, check-safety, missing-information) and "
          "its options");
    }
    const auto& [command, options] = entries.front();
    const StepDescription& description = find_command(command, options, kStepCommands, "step");
    Step step;
    step.command = description.command;
    const int nth = ++count[command];
    step.name = nth == 1 ? command : command + "-" + std::to_string(nth);
    step.options = read_options(description, options, false);
    steps.push_back(step);
  }
  return steps;
}

// `run`: one command and its options, run instead of an exploration.
std::optional<Step> read_run(const SpecNode& node) {
  if (!node.present()) return std::nullopt;
  const auto entries = node.entries();
  if (entries.size() != 1) node.fail("expected one command (check-safety) and its options");
  const auto& [command, options] = entries.front();
  const StepDescription& description = find_command(command, options, kRunCommands, "run command");
  return Step{description.command, command, read_options(description, options, true)};
}

// An `after` entry's group_by: axes of this study (`explorer` for explorer.kind), or
// `case` when it has cases; none twice.
std::vector<std::string> read_group_by(const SpecNode& node, const std::vector<Axis>& axes,
                                       bool has_cases) {
  std::vector<std::string> known;
  for (const Axis& axis : axes) known.push_back(axis.key);
  if (has_cases) known.push_back("case");
  std::vector<std::string> keys;
  for (const SpecNode& item : node.items()) {
    const std::string given = item.text();
    const std::string key = given == kExplorerShorthand ? kExplorerKey : given;
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      item.fail("names no axis of this study (its axes: " +
                (known.empty() ? std::string("none") : join(known)) + ")");
    }
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) item.fail("given twice");
    keys.push_back(key);
  }
  return keys;
}

std::vector<After> read_after(const SpecNode& node, const std::vector<Axis>& axes, bool has_cases) {
  std::vector<After> after;
  std::set<std::string> names;
  for (const SpecNode& item : node.items()) {
    if (!item.yaml().IsMap()) {
      item.fail(
          "expected a map: a command (compare-planners, accuracy) and its options, group_by, "
          "name");
    }
    const StepDescription* description = nullptr;
    // Not a SpecNode assigned later: assigning a YAML::Node rewrites the node it refers to.
    std::optional<SpecNode> options;
    for (const auto& [key, value] : item.entries()) {
      if (key == "name" || key == "group_by") continue;
      if (description != nullptr) {
        value.fail(std::string("one command per after entry (it has ") + description->name +
                   "); give another entry");
      }
      description = &find_command(key, value, kAfterCommands, "after command");
      options.emplace(value);
    }
    if (description == nullptr) {
      item.fail("an after entry needs a command (compare-planners, accuracy)");
    }
    After entry;
    entry.step.command = description->command;
    entry.step.name = item["name"].present() ? read_label(item["name"]) : description->name;
    if (!names.insert(entry.step.name).second) {
      item.fail("after '" + entry.step.name + "' given twice (name: tells them apart)");
    }
    entry.step.options = read_options(*description, *options, false);
    entry.group_by = read_group_by(item["group_by"], axes, has_cases);
    after.push_back(entry);
  }
  return after;
}

// `oracle`: `curious oracle`'s options, the axes it is grouped by and the settings of its
// world.
std::optional<Oracle> read_oracle(const SpecNode& node, const std::vector<Axis>& axes,
                                  bool has_cases) {
  if (!node.present()) return std::nullopt;
  if (!node.yaml().IsMap()) {
    node.fail(
        "expected a map: repeats, seed, reference-transitions, start-attempts, agent, "
        "group_by, set");
  }
  const StepDescription& description =
      find_command("oracle", node, {StepCommand::kOracle}, "oracle command");
  std::vector<std::string> keys = {"group_by", "set"};
  for (const auto& option : description.options) keys.push_back(option.name);
  node.expect_keys(keys);
  Oracle oracle;
  for (const auto& [key, value] : node.entries()) {
    if (key == "group_by" || key == "set") continue;
    for (const auto& option : description.options) {
      if (key == option.name) check_option(option, value);
    }
    oracle.options.push_back({key, value_text(value)});
  }
  oracle.set = read_settings(node["set"]);
  for (const Setting& s : oracle.set) {
    if (s.key == "seed") node["set"].fail("the oracle's seed is its option seed:, not a setting");
  }
  oracle.group_by = read_group_by(node["group_by"], axes, has_cases);
  return oracle;
}

bool has_step(const std::vector<Step>& steps, StepCommand command) {
  return std::any_of(steps.begin(), steps.end(),
                     [&](const Step& step) { return step.command == command; });
}

// What the oracle, the missing-information steps and the accuracy summary need of each
// other, said where the file has what is missing.
void check_oracle_use(const Study& study, const SpecNode& root) {
  const bool measured = has_step(study.steps, StepCommand::kMissingInformation);
  if (measured && !study.oracle) {
    root["steps"].fail(
        "a missing-information step needs the study's oracle: (docs/study-format.md)");
  }
  const std::vector<SpecNode> entries = root["after"].items();
  for (size_t nth = 0; nth < study.after.size(); ++nth) {
    if (study.after[nth].step.command == StepCommand::kAccuracy && !measured) {
      entries[nth].fail(
          "accuracy reads each run's missing-information.csv: the study needs "
          "a missing-information step");
    }
  }
  if (study.oracle && study.run) {
    root["oracle"].fail(std::string("a study whose runs are ") + study.run->name +
                        " (run:) explores nothing to judge against an oracle");
  }
}

std::string scripts_dir() { return std::string(CURIOUS_SOURCE_DIR) + "/scripts"; }

std::vector<Stats> read_stats(const SpecNode& node) {
  std::vector<Stats> stats;
  std::set<std::string> names;
  for (const SpecNode& item : node.items()) {
    item.expect_keys({"name", "script", "args"});
    Stats entry;
    const SpecNode script = item["script"];
    if (!script.present()) item.fail("a stats entry needs a script (a file of scripts/)");
    entry.script = script.text();
    if (entry.script.find('/') != std::string::npos ||
        !spec::is_file(scripts_dir() + "/" + entry.script)) {
      script.fail("no script '" + entry.script + "' in " + scripts_dir());
    }
    entry.name =
        item["name"].present() ? read_label(item["name"]) : fs::path(entry.script).stem().string();
    if (!names.insert(entry.name).second) item.fail("stats '" + entry.name + "' given twice");
    for (const SpecNode& arg : item["args"].items()) entry.args.push_back(value_text(arg));
    stats.push_back(entry);
  }
  return stats;
}

Study read_study(const SpecNode& root, const std::string& path) {
  root.expect_keys({"name", "spec", "experiment", "seeds", "axes", "set", "cases", "run", "oracle",
                    "steps", "after", "stats"});
  if (!root.yaml().IsMap()) root.fail("expected a map of a study's keys (docs/study-format.md)");
  const std::string folder = fs::path(path).parent_path().string();
  Study study;
  study.file = path;
  if (!root["name"].present()) root.fail("required key 'name' is missing");
  study.name = read_label(root["name"]);
  study.spec = read_spec_source(root, folder);
  study.seeds = read_seeds(root["seeds"]);
  study.axes = read_axes(root["axes"]);
  study.set = read_settings(root["set"]);
  study.cases = read_cases(root["cases"], folder);
  study.run = read_run(root["run"]);
  study.steps = read_steps(root["steps"]);
  study.after = read_after(root["after"], study.axes, !study.cases.empty());
  study.oracle = read_oracle(root["oracle"], study.axes, !study.cases.empty());
  check_oracle_use(study, root);
  if (study.run) {
    // Steps and after entries read an exploration's model, which such a run has not.
    for (const char* key : {"steps", "after"}) {
      if (root[key].present()) {
        root[key].fail(std::string("a study whose runs are ") + study.run->name +
                       " (run:) explores nothing, so it has no " + key);
      }
    }
  }
  study.stats = read_stats(root["stats"]);
  if (!study.spec.given()) {
    const bool every_case =
        !study.cases.empty() && std::all_of(study.cases.begin(), study.cases.end(),
                                            [](const Case& c) { return c.spec.given(); });
    const bool experiment_axis =
        std::any_of(study.axes.begin(), study.axes.end(),
                    [](const Axis& a) { return a.key == kExperimentAxis; });
    if (!every_case && !experiment_axis) {
      root.fail(
          "required: spec (a file) or experiment (a shipped spec's name), here or in "
          "every case");
    }
  }
  return study;
}

void emit_settings(YAML::Emitter& out, const std::vector<Setting>& settings) {
  out << YAML::BeginMap;
  for (const Setting& s : settings) out << YAML::Key << s.key << YAML::Value << YAML::Load(s.value);
  out << YAML::EndMap;
}

// `command: {options}`, as a step, a run or an after entry writes it.
void emit_command(YAML::Emitter& out, const Step& step) {
  out << YAML::Key << step_command_name(step.command) << YAML::Value;
  emit_settings(out, step.options);
}

void emit_source(YAML::Emitter& out, const SpecSource& source) {
  if (!source.path.empty()) out << YAML::Key << "spec" << YAML::Value << source.path;
  if (!source.experiment.empty()) {
    out << YAML::Key << "experiment" << YAML::Value << source.experiment;
  }
}

}  // namespace

const char* step_command_name(StepCommand command) {
  for (const auto& d : step_descriptions()) {
    if (d.command == command) return d.name;
  }
  return "";
}

bool step_option_is_flag(StepCommand command, const std::string& option) {
  for (const auto& d : step_descriptions()) {
    for (const auto& o : d.options) {
      if (d.command == command && option == o.name) return o.type == OptionType::kFlag;
    }
  }
  return false;
}

std::vector<std::string> step_option_arguments(const Step& step) {
  std::vector<std::string> arguments;
  for (const Setting& option : step.options) {
    if (step_option_is_flag(step.command, option.key)) {
      if (option.value == "true") arguments.push_back("--" + option.key);
    } else {
      arguments.insert(arguments.end(), {"--" + option.key, option.value});
    }
  }
  return arguments;
}

Study read_study_file(const std::string& path) {
  return read_study(SpecNode::load_file(path, kKind), path);
}

Study read_study_text(const std::string& text, const std::string& path) {
  return read_study(SpecNode::parse(text, path, kKind), path);
}

std::string study_to_yaml(const Study& study) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << study.name;
  emit_source(out, study.spec);
  out << YAML::Key << "seeds" << YAML::Value << YAML::Flow << study.seeds;
  if (!study.axes.empty()) {
    out << YAML::Key << "axes" << YAML::Value << YAML::BeginMap;
    for (const Axis& axis : study.axes) {
      out << YAML::Key << axis.key << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const auto& value : axis.values) out << YAML::Load(value);
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  if (!study.set.empty()) {
    out << YAML::Key << "set" << YAML::Value;
    emit_settings(out, study.set);
  }
  if (!study.cases.empty()) {
    out << YAML::Key << "cases" << YAML::Value << YAML::BeginSeq;
    for (const Case& c : study.cases) {
      out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << c.name;
      emit_source(out, c.spec);
      if (!c.set.empty()) {
        out << YAML::Key << "set" << YAML::Value;
        emit_settings(out, c.set);
      }
      if (!c.seeds.empty()) out << YAML::Key << "seeds" << YAML::Value << YAML::Flow << c.seeds;
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (study.run) {
    out << YAML::Key << "run" << YAML::Value << YAML::BeginMap;
    emit_command(out, *study.run);
    out << YAML::EndMap;
  }
  if (study.oracle) {
    out << YAML::Key << "oracle" << YAML::Value << YAML::BeginMap;
    for (const Setting& s : study.oracle->options) {
      out << YAML::Key << s.key << YAML::Value << YAML::Load(s.value);
    }
    out << YAML::Key << "group_by" << YAML::Value << YAML::Flow << study.oracle->group_by;
    if (!study.oracle->set.empty()) {
      out << YAML::Key << "set" << YAML::Value;
      emit_settings(out, study.oracle->set);
    }
    out << YAML::EndMap;
  }
  if (!study.steps.empty()) {
    out << YAML::Key << "steps" << YAML::Value << YAML::BeginSeq;
    for (const Step& step : study.steps) {
      out << YAML::BeginMap;
      emit_command(out, step);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!study.after.empty()) {
    out << YAML::Key << "after" << YAML::Value << YAML::BeginSeq;
    for (const After& after : study.after) {
      out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << after.step.name;
      out << YAML::Key << "group_by" << YAML::Value << YAML::Flow << after.group_by;
      emit_command(out, after.step);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!study.stats.empty()) {
    out << YAML::Key << "stats" << YAML::Value << YAML::BeginSeq;
    for (const Stats& s : study.stats) {
      out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name;
      out << YAML::Key << "script" << YAML::Value << s.script;
      out << YAML::Key << "args" << YAML::Value << YAML::Flow << s.args << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
  return std::string("# Written by curious study from ") + study.file +
         "; read by curious study-run and --status.\n" + out.c_str() + "\n";
}

}  // namespace curious::study
