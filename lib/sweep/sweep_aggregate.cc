#include "lib/sweep/sweep_aggregate.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "lib/config/controller_names.h"
#include "lib/core/csv_line.h"
#include "lib/core/number_format.h"
#include "lib/evaluate/evaluation.h"
#include "lib/evaluate/evaluation_summary.h"
#include "lib/run/atomic_file.h"
#include "lib/world/csv_table.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A CSV file as text cells, addressed by column name.
struct TextTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::size_t Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw DataError(file + ": no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  }
  double Number(std::size_t row, const std::string& name) const {
    const std::string& cell = rows[row][Column(name)];
    try {
      return std::stod(cell);
    } catch (const std::exception&) {
      throw DataError(file + ":" + std::to_string(row + 2) + ": column '" + name + "': expected a number, got '" +
                      cell + "'");
    }
  }
};

TextTable ReadTextTable(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw DataError(path.string() + ": cannot open");
  TextTable t;
  t.file = path.string();
  std::string line;
  if (!std::getline(in, line)) throw DataError(t.file + ": empty");
  StripByteOrderMark(line);
  StripCarriageReturn(line);
  t.header = SplitCsvLine(line);
  for (int n = 2; std::getline(in, line); ++n) {
    StripCarriageReturn(line);
    if (IsBlankLine(line)) continue;
    t.rows.push_back(SplitCsvLine(line));
    if (t.rows.back().size() != t.header.size())
      throw DataError(t.file + ":" + std::to_string(n) + ": " + std::to_string(t.rows.back().size()) +
                      " fields, the header has " + std::to_string(t.header.size()));
  }
  return t;
}

struct Stats {
  double mean = kNaN, std_dev = kNaN, min = kNaN, max = kNaN;
};

/// Mean and sample standard deviation (n − 1; NaN for one value) of the finite values.
Stats Summarise(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  Stats s;
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std_dev = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

std::string PlusMinus(const Stats& s, int digits) {
  if (std::isnan(s.mean)) return "–";
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << s.mean;
  if (!std::isnan(s.std_dev)) o << " ± " << s.std_dev;
  return o.str();
}

/// Jobs of `kind` grouped by entry, in sweep order.
std::vector<std::pair<std::string, std::vector<const SweepJob*>>> ByEntry(const SweepSpec& spec, SweepJob::Kind kind) {
  std::vector<std::pair<std::string, std::vector<const SweepJob*>>> out;
  for (const auto& j : spec.jobs) {
    if (j.kind != kind) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& e) { return e.first == j.entry; });
    if (it == out.end()) {
      out.push_back({j.entry, {}});
      it = out.end() - 1;
    }
    it->second.push_back(&j);
  }
  return out;
}

}  // namespace

void WriteSweepAggregate(const SweepSpec& spec, const fs::path& out_dir) {
  std::ostringstream csv_e, csv_t, md;
  md << "# Sweep `" << spec.name << "`: mean ± sample standard deviation over the seeds\n\n";

  csv_e << "evaluation,controller,scenario,d0_m,seeds,mean_kj_per_km,std_kj_per_km,min_seed_kj_per_km,"
           "max_seed_kj_per_km,below_rmpc_pct,std_below_rmpc_pct,collision_steps,constraint_violations,fallbacks\n";
  const auto evals = ByEntry(spec, SweepJob::Kind::kEvaluate);
  if (!evals.empty())
    md << "## Evaluations (holistic kJ/km per seed: the mean over the cases)\n\n"
       << "| evaluation | controller | d0 (m) | seeds | holistic kJ/km | below rmpc (%) | collision steps | "
          "violations | fallbacks |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [entry, jobs] : evals) {
    std::vector<TextTable> tables;
    for (const SweepJob* j : jobs) tables.push_back(ReadTextTable(out_dir / j->id / "summary.csv"));
    const TextTable& first = tables.front();
    for (std::size_t r = 0; r < first.rows.size(); ++r) {
      const std::string controller = first.rows[r][first.Column("controller")];
      const std::string scenario = first.rows[r][first.Column("scenario")];
      const std::string d0 = first.rows[r][first.Column("d0_m")];
      std::vector<double> means, below;
      double collisions = 0, violations = 0, fallbacks = 0;
      for (const TextTable& t : tables) {
        double mine = kNaN, rmpc = kNaN;
        for (std::size_t q = 0; q < t.rows.size(); ++q) {
          if (t.rows[q][t.Column("d0_m")] != d0) continue;
          const std::string c = t.rows[q][t.Column("controller")];
          if (c == controller_names::kRmpc) rmpc = t.Number(q, "mean_kj_per_km");
          if (c != controller) continue;
          mine = t.Number(q, "mean_kj_per_km");
          collisions += t.Number(q, "collision_steps");
          violations += t.Number(q, "constraint_violations");
          fallbacks += t.Number(q, "fallbacks");
        }
        means.push_back(mine);
        if (controller != controller_names::kRmpc && ParseChoice<WorldScenario>(scenario) != WorldScenario::kA &&
            std::isfinite(rmpc))
          below.push_back(ImprovementPercent(rmpc, mine));
      }
      const Stats m = Summarise(means), b = Summarise(below);
      csv_e << entry << "," << controller << "," << scenario << "," << d0 << "," << tables.size() << ","
            << FormatNumber(m.mean, kDataNumber) << "," << FormatNumber(m.std_dev, kDataNumber) << ","
            << FormatNumber(m.min, kDataNumber) << "," << FormatNumber(m.max, kDataNumber) << ","
            << FormatNumber(b.mean, kDataNumber) << "," << FormatNumber(b.std_dev, kDataNumber) << "," << collisions
            << "," << violations << "," << fallbacks << "\n";
      md << "| " << entry << " | " << controller << " | " << d0 << " | " << tables.size() << " | " << PlusMinus(m, 2)
         << " | " << PlusMinus(b, 2) << " | " << collisions << " | " << violations << " | " << fallbacks << " |\n";
    }
  }

  csv_t << "run,seeds,episodes,final_return_mean,final_return_std,final_holistic_kj_per_km_mean,"
           "final_holistic_kj_per_km_std,collisions,constraint_violations\n";
  const auto trains = ByEntry(spec, SweepJob::Kind::kTrain);
  if (!trains.empty())
    md << "\n## Training runs (last 10 % of the episodes of each seed)\n\n"
       << "| run | seeds | episodes | return | holistic kJ/km | collisions | violations |\n"
       << "|---|---|---|---|---|---|---|\n";
  for (const auto& [entry, jobs] : trains) {
    std::vector<double> returns, energies;
    double collisions = 0, violations = 0, episodes = 0;
    for (const SweepJob* j : jobs) {
      const TextTable t = ReadTextTable(out_dir / j->id / "metrics.csv");
      const std::size_t n = t.rows.size(), tail = std::max<std::size_t>(1, n / 10);
      std::vector<double> ret, kj;
      for (std::size_t r = 0; r < n; ++r) {
        collisions += t.Number(r, "collisions");
        violations += t.Number(r, "constraint_violations");
        if (r + tail >= n) {
          ret.push_back(t.Number(r, "return"));
          kj.push_back(t.Number(r, "holistic_kj_per_km"));
        }
      }
      episodes = static_cast<double>(n);
      returns.push_back(Summarise(ret).mean);
      energies.push_back(Summarise(kj).mean);
    }
    const Stats r = Summarise(returns), e = Summarise(energies);
    csv_t << entry << "," << jobs.size() << "," << episodes << "," << FormatNumber(r.mean, kDataNumber) << ","
          << FormatNumber(r.std_dev, kDataNumber) << "," << FormatNumber(e.mean, kDataNumber) << ","
          << FormatNumber(e.std_dev, kDataNumber) << "," << collisions << "," << violations << "\n";
    md << "| " << entry << " | " << jobs.size() << " | " << episodes << " | " << PlusMinus(r, 1) << " | "
       << PlusMinus(e, 2) << " | " << collisions << " | " << violations << " |\n";
  }
  WriteFileAtomically(out_dir / "aggregate_eval.csv", csv_e.str());
  WriteFileAtomically(out_dir / "aggregate_train.csv", csv_t.str());
  WriteFileAtomically(out_dir / "aggregate.md", md.str());
}

}  // namespace ecodrive
