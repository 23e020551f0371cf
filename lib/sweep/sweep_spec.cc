#include "lib/sweep/sweep_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "lib/config/config_error.h"
#include "lib/config/config_loader.h"
#include "lib/control/controller_registry.h"
#include "lib/control/model_assumptions.h"
#include "lib/core/number_text.h"
#include "lib/evaluate/evaluation.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

/// Reads the sweep file's nodes with messages "FILE: key 'a.b': expected ..., got ... (line N)".
class SweepReader {
 public:
  explicit SweepReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& expected, const YAML::Node& got) const {
    std::ostringstream m;
    m << file_ << ": key '" << key << "': expected " << expected;
    if (got.IsDefined()) {
      m << ", got " << (got.IsScalar() ? "'" + got.Scalar() + "'" : got.IsSequence() ? "a list" : got.IsMap() ? "a mapping" : "nothing");
      if (got.Mark().line >= 0) m << " (line " << got.Mark().line + 1 << ")";
    }
    throw ConfigError(m.str());
  }
  void Keys(const YAML::Node& map, const std::string& key, const std::set<std::string>& known) const {
    if (!map.IsMap()) Fail(key.empty() ? "<root>" : key, "a mapping", map);
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!known.count(k)) {
        std::string list;
        for (const auto& s : known) list += (list.empty() ? "" : ", ") + s;
        throw ConfigError(file_ + ": unknown key '" + (key.empty() ? k : key + "." + k) + "' (line " +
                          std::to_string(kv.first.Mark().line + 1) + "); known keys here: " + list);
      }
    }
  }
  std::string String(const YAML::Node& n, const std::string& key, bool required) const {
    if (!n.IsDefined() || n.IsNull()) {
      if (required) Fail(key, "a string (required)", n);
      return "";
    }
    if (!n.IsScalar()) Fail(key, "a string", n);
    return n.Scalar();
  }
  /// A name usable as a directory name: letters, digits, '_', '-', '.'.
  std::string Name(const YAML::Node& n, const std::string& key) const {
    const std::string s = String(n, key, true);
    const bool ok = !s.empty() && s[0] != '.' && std::all_of(s.begin(), s.end(), [](unsigned char c) {
      return std::isalnum(c) || c == '_' || c == '-' || c == '.';
    });
    if (!ok) Fail(key, "a name of letters, digits, '_', '-', '.'", n);
    return s;
  }
  std::vector<std::string> Strings(const YAML::Node& n, const std::string& key) const {
    std::vector<std::string> out;
    if (!n.IsDefined() || n.IsNull()) return out;
    if (!n.IsSequence()) Fail(key, "a list of strings", n);
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(String(n[i], key + "[" + std::to_string(i) + "]", true));
    return out;
  }
  std::vector<std::int64_t> Seeds(const YAML::Node& n, const std::string& key) const {
    std::vector<std::int64_t> out;
    if (!n.IsDefined() || n.IsNull()) return out;
    if (!n.IsSequence()) Fail(key, "a list of integer seeds", n);
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = key + "[" + std::to_string(i) + "]";
      // The config's own integer parser: decimal only (no 0x10, 1e3), no wrap-around.
      const auto parsed = n[i].IsScalar() ? number_text::ParseInteger<std::int64_t>(n[i].Scalar()) : std::nullopt;
      if (!parsed) Fail(k, "an integer seed in [0, 9223372036854775807]", n[i]);
      const std::int64_t s = *parsed;
      if (s < 0) Fail(k, "a seed >= 0", n[i]);
      if (std::find(out.begin(), out.end(), s) != out.end()) Fail(k, "distinct seeds", n[i]);
      out.push_back(s);
    }
    return out;
  }
  /// A config path relative to the sweep file; must exist.
  std::string ConfigPath(const YAML::Node& n, const std::string& key) const {
    const fs::path p = fs::path(file_).parent_path() / String(n, key, true);
    if (!fs::is_regular_file(p)) Fail(key, "an existing config file (relative to the sweep file: " + p.string() + ")", n);
    return p.lexically_normal().string();
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

std::string SeedSuffix(const std::optional<std::int64_t>& seed) {
  return seed ? "_s" + std::to_string(*seed) : "";
}

/// The seeds an entry runs: its own `seeds` (a subset of the sweep's, when the sweep has any).
std::vector<std::optional<std::int64_t>> EntrySeeds(const SweepReader& r, const YAML::Node& node,
                                                    const std::string& key,
                                                    const std::vector<std::int64_t>& sweep_seeds) {
  std::vector<std::int64_t> seeds = r.Seeds(node["seeds"], key + ".seeds");
  if (node["seeds"].IsDefined() && !sweep_seeds.empty())
    for (std::size_t i = 0; i < seeds.size(); ++i)
      if (std::find(sweep_seeds.begin(), sweep_seeds.end(), seeds[i]) == sweep_seeds.end())
        r.Fail(key + ".seeds[" + std::to_string(i) + "]", "one of the sweep's seeds", node["seeds"][i]);
  if (!node["seeds"].IsDefined()) seeds = sweep_seeds;
  std::vector<std::optional<std::int64_t>> out(seeds.begin(), seeds.end());
  if (out.empty()) out.push_back(std::nullopt);
  return out;
}

/// The grid's combinations, in file order (last key fastest): (override list, name tag).
std::vector<std::pair<std::vector<std::string>, std::string>> GridPoints(const SweepReader& r, const YAML::Node& grid,
                                                                         const std::string& key) {
  std::vector<std::pair<std::vector<std::string>, std::string>> points = {{{}, ""}};
  if (!grid.IsDefined() || grid.IsNull()) return points;
  if (!grid.IsMap()) r.Fail(key, "a mapping of config keys to lists of values", grid);
  for (const auto& kv : grid) {
    const std::string k = kv.first.as<std::string>();
    if (!kv.second.IsSequence() || kv.second.size() == 0) r.Fail(key + "." + k, "a non-empty list of values", kv.second);
    std::vector<std::pair<std::vector<std::string>, std::string>> next;
    for (const auto& p : points)
      for (std::size_t i = 0; i < kv.second.size(); ++i) {
        const std::string v = r.String(kv.second[i], key + "." + k + "[" + std::to_string(i) + "]", true);
        std::string tag = k + "=" + v;
        for (char& c : tag)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '='))
            c = '-';
        auto q = p;
        q.first.push_back(k + "=" + v);
        q.second += "__" + tag;
        next.push_back(q);
      }
    points = next;
  }
  return points;
}

}  // namespace

std::string SweepJob::Description() const {
  std::ostringstream o;
  o << "kind: " << (kind == Kind::kTrain ? "train" : kind == Kind::kEvaluate ? "evaluate" : "report") << "\n";
  o << "id: " << id << "\n";
  if (!config.empty()) o << "config: " << fs::weakly_canonical(config).string() << "\n";
  for (const auto& s : overrides) o << "set: " << s << "\n";
  if (seed) o << "seed: " << *seed << "\n";
  for (const auto& p : policies) o << "policy: " << p << "\n";
  for (const auto& a : report_args) o << "report: " << a << "\n";
  return o.str();
}

SweepSpec LoadSweepSpec(const std::string& path) {
  if (!fs::is_regular_file(path)) throw ConfigError(path + ": sweep file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  const SweepReader r(path);
  r.Keys(root, "", {"name", "seeds", "data_dir", "train", "evaluate", "report"});
  SweepSpec spec;
  spec.file = path;
  spec.name = r.Name(root["name"], "name");
  spec.data_dir = r.String(root["data_dir"], "data_dir", false);
  const std::vector<std::int64_t> seeds = r.Seeds(root["seeds"], "seeds");

  // Train runs: entry x grid point x seed. `runs` maps a run name (entry + grid tag) to its jobs.
  std::map<std::string, std::map<std::optional<std::int64_t>, std::string>> runs;
  std::map<std::string, std::vector<std::string>> entry_runs;  // entry name -> its run names
  const YAML::Node train = root["train"];
  if (train.IsDefined() && !train.IsNull() && !train.IsSequence()) r.Fail("train", "a list of train entries", train);
  for (std::size_t i = 0; train.IsDefined() && i < train.size(); ++i) {
    const std::string key = "train[" + std::to_string(i) + "]";
    const YAML::Node e = train[i];
    r.Keys(e, key, {"name", "config", "set", "seeds", "grid"});
    const std::string name = r.Name(e["name"], key + ".name");
    if (entry_runs.count(name)) r.Fail(key + ".name", "a name no other train entry has", e["name"]);
    const std::string config = r.ConfigPath(e["config"], key + ".config");
    const auto set = r.Strings(e["set"], key + ".set");
    for (const auto& [grid_set, tag] : GridPoints(r, e["grid"], key + ".grid")) {
      const std::string run = name + tag;
      entry_runs[name].push_back(run);
      for (const auto& seed : EntrySeeds(r, e, key, seeds)) {
        SweepJob job;
        job.kind = SweepJob::Kind::kTrain;
        job.entry = run;
        job.id = "train/" + run + SeedSuffix(seed);
        job.config = config;
        job.overrides = set;
        job.overrides.insert(job.overrides.end(), grid_set.begin(), grid_set.end());
        if (seed) job.overrides.push_back("seed=" + std::to_string(*seed));
        job.seed = seed;
        try {
          // As `ecodrive train` will check it: noise beyond W fails here, not hours later.
          const ExperimentConfig loaded = LoadExperimentConfig(job.config, job.overrides);
          if (FindController(ChoiceText(loaded.train.algorithm)).certified) RequireDisturbanceWithinMpcBound(loaded);
        } catch (const ConfigError& err) {
          throw ConfigError(path + ": " + key + " (" + job.id + "): " + err.what());
        }
        runs[run][seed] = job.id;
        spec.jobs.push_back(job);
      }
    }
  }

  // Evaluations: per seed of their policies (once without policies).
  std::map<std::string, std::vector<std::string>> eval_jobs;  // entry name -> job ids
  const YAML::Node evaluate = root["evaluate"];
  if (evaluate.IsDefined() && !evaluate.IsNull() && !evaluate.IsSequence())
    r.Fail("evaluate", "a list of evaluate entries", evaluate);
  for (std::size_t i = 0; evaluate.IsDefined() && i < evaluate.size(); ++i) {
    const std::string key = "evaluate[" + std::to_string(i) + "]";
    const YAML::Node e = evaluate[i];
    r.Keys(e, key, {"name", "config", "set", "seeds", "policies"});
    const std::string name = r.Name(e["name"], key + ".name");
    if (eval_jobs.count(name)) r.Fail(key + ".name", "a name no other evaluate entry has", e["name"]);
    const std::string config = r.ConfigPath(e["config"], key + ".config");
    const auto set = r.Strings(e["set"], key + ".set");
    std::vector<std::pair<std::string, std::string>> policies;  // label, run/file
    const YAML::Node p = e["policies"];
    if (p.IsDefined() && !p.IsNull()) {
      if (!p.IsMap()) r.Fail(key + ".policies", "a mapping LABEL: TRAIN_RUN/FILE", p);
      for (const auto& kv : p) {
        const std::string label = kv.first.as<std::string>();
        const std::string ref = r.String(kv.second, key + ".policies." + label, true);
        const auto slash = ref.find('/');
        if (slash == std::string::npos || slash == 0 || slash + 1 == ref.size() || !runs.count(ref.substr(0, slash)))
          r.Fail(key + ".policies." + label, "TRAIN_RUN/FILE with TRAIN_RUN a train run of this sweep", kv.second);
        policies.emplace_back(label, ref);
      }
    }
    const auto entry_seeds = policies.empty() ? std::vector<std::optional<std::int64_t>>{std::nullopt}
                                              : EntrySeeds(r, e, key, seeds);
    if (policies.empty() && e["seeds"].IsDefined()) r.Fail(key + ".seeds", "no seeds for an evaluation without policies", e["seeds"]);
    for (const auto& seed : entry_seeds) {
      SweepJob job;
      job.kind = SweepJob::Kind::kEvaluate;
      job.entry = name;
      job.id = "eval/" + name + SeedSuffix(seed);
      job.config = config;
      job.overrides = set;
      job.seed = seed;
      for (const auto& [label, ref] : policies) {
        const std::string run = ref.substr(0, ref.find('/'));
        const auto it = runs[run].find(seed);
        if (it == runs[run].end())
          r.Fail(key + ".policies." + label, "a train run with seed " + (seed ? std::to_string(*seed) : "-"), p[label]);
        job.policies.push_back(label + "=" + it->second + ref.substr(ref.find('/')));
      }
      try {
        const ExperimentConfig loaded = LoadExperimentConfig(job.config, job.overrides);
        ParseControllerSpecs(loaded, job.policies);  // every spec, its policy and model assumptions
      } catch (const std::exception& err) {
        throw ConfigError(path + ": " + key + " (" + job.id + "): " + err.what());
      }
      eval_jobs[name].push_back(job.id);
      spec.jobs.push_back(job);
    }
  }

  // The report over the job directories.
  const YAML::Node report = root["report"];
  if (report.IsDefined() && !report.IsNull()) {
    r.Keys(report, "report", {"eval", "scenarios", "seeds", "runs"});
    SweepJob job;
    job.kind = SweepJob::Kind::kReport;
    job.id = "report";
    auto first_of = [&](const std::string& key) {
      std::vector<std::string> ids;
      const auto names = r.Strings(report[key], "report." + key);
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (!eval_jobs.count(names[i]))
          r.Fail("report." + key + "[" + std::to_string(i) + "]", "the name of an evaluate entry", report[key][i]);
        ids.push_back(eval_jobs[names[i]].front());
      }
      return ids;
    };
    const auto evals = first_of("eval");
    if (evals.empty()) r.Fail("report.eval", "at least one evaluate entry", report["eval"]);
    job.report_args.push_back("--eval");
    job.report_args.insert(job.report_args.end(), evals.begin(), evals.end());
    const auto scen = first_of("scenarios");
    if (!scen.empty()) {
      job.report_args.push_back("--scenarios");
      job.report_args.insert(job.report_args.end(), scen.begin(), scen.end());
    }
    const std::string seeds_of = r.String(report["seeds"], "report.seeds", false);
    if (!seeds_of.empty()) {
      if (!eval_jobs.count(seeds_of)) r.Fail("report.seeds", "the name of an evaluate entry", report["seeds"]);
      job.report_args.push_back("--seeds");
      job.report_args.insert(job.report_args.end(), eval_jobs[seeds_of].begin(), eval_jobs[seeds_of].end());
    }
    const auto run_names = r.Strings(report["runs"], "report.runs");
    if (!run_names.empty()) job.report_args.push_back("--runs");
    for (std::size_t i = 0; i < run_names.size(); ++i) {
      std::vector<std::string> names = entry_runs.count(run_names[i]) ? entry_runs[run_names[i]] : std::vector<std::string>{};
      if (names.empty() && runs.count(run_names[i])) names.push_back(run_names[i]);
      if (names.empty())
        r.Fail("report.runs[" + std::to_string(i) + "]", "the name of a train entry or run", report["runs"][i]);
      for (const auto& n : names)
        for (const auto& [seed, id] : runs[n]) job.report_args.push_back(id);
    }
    job.report_args.push_back("--out");
    job.report_args.push_back("report");
    spec.jobs.push_back(job);
  }
  if (spec.jobs.empty()) throw ConfigError(path + ": no jobs (give 'train' and/or 'evaluate' entries)");
  return spec;
}

}  // namespace ecodrive
