// `ecodrive calibrate --events FILE --out cases.csv`: fits each NGSIM event's IDM time
// headway T by open-loop rollout against the recorded leader (SPEC §6, offline form).
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "app/commands.h"
#include "app/config_options.h"
#include "lib/world/idm_calibration.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive::app {
namespace {

struct CalibrateOptions {
  ConfigOptions config;
  std::string events;
  std::string out;
  IdmCalibrationOptions fit;
};

void RunCalibrate(const CalibrateOptions& o) {
  const ExperimentConfig config = o.config.Load();
  const std::string events = o.events.empty() ? ResolveDataDir(config) + "/ngsim_i80_events/events.csv" : o.events;
  const auto start = std::chrono::steady_clock::now();
  const auto pairs = LoadNgsimEventPairs(events);
  const IdmModel idm(config.world.idm);
  const auto results = CalibrateIdmCases(pairs, idm, o.fit);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::ofstream out(o.out);
  if (!out) throw std::runtime_error(o.out + ": cannot open for writing");
  out << "event_id,T_s,fit_rmse,n_samples,in_range,at_search_bound,duration_s,mean_speed_mps\n"
      << std::setprecision(8);
  int in_range = 0, at_bound = 0;
  for (const auto& r : results) {
    out << r.event_id << "," << r.time_headway << "," << r.fit_rmse << "," << r.n_samples << ","
        << (r.in_range ? 1 : 0) << "," << (r.at_search_bound ? 1 : 0) << "," << r.duration_s << ","
        << r.mean_follower_speed << "\n";
    in_range += r.in_range;
    at_bound += r.at_search_bound;
  }
  out.flush();
  if (!out) throw std::runtime_error(o.out + ": write failed");
  std::cout << "calibrate: " << results.size() << " events fitted from " << events << " (T searched in ["
            << o.fit.t_min << ", " << o.fit.t_max << "] s, spacing RMSE of an open-loop IDM rollout), "
            << in_range << " with T in [" << o.fit.accept_min << ", " << o.fit.accept_max << "] s, " << at_bound
            << " at a search bound; " << std::fixed << std::setprecision(2) << seconds << " s on "
            << o.fit.threads << " threads\n"
            << "cases: " << o.out << "\n";
}

}  // namespace

void RegisterCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  o->fit.threads = static_cast<int>(std::max(1u, std::min(2u, std::thread::hardware_concurrency())));
  CLI::App* cmd = app.add_subcommand("calibrate", "Fit each NGSIM car-following event's IDM time headway T");
  o->config.AddTo(cmd);
  cmd->add_option("--events", o->events, "NGSIM events CSV (default: DATA_DIR/ngsim_i80_events/events.csv)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "cases CSV to write")->required();
  cmd->add_option("--t-min", o->fit.t_min, "lower end of the T search, s")
      ->capture_default_str()
      ->check(InBounds(Positive()));
  cmd->add_option("--t-max", o->fit.t_max, "upper end of the T search, s")
      ->capture_default_str()
      ->check(InBounds(Positive()));
  cmd->add_option("--grid", o->fit.grid_points, "coarse grid points before golden section")
      ->capture_default_str()
      ->check(InBounds(AtLeast(2), /*integer=*/true));
  cmd->add_option("--threads", o->fit.threads, "worker threads")
      ->capture_default_str()
      ->check(InBounds(AtLeast(1), /*integer=*/true));
  cmd->callback([o] {
    if (!(o->fit.t_min > 0.0 && o->fit.t_min < o->fit.t_max))
      throw std::invalid_argument("calibrate: need 0 < --t-min < --t-max");
    RunCalibrate(*o);
  });
}

}  // namespace ecodrive::app
