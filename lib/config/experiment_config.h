#pragma once
/// @file The root of every YAML experiment config.

#include <cstdint>
#include <string>

#include "lib/config/bounds.h"
#include "lib/config/controllers_config.h"
#include "lib/config/cosim_config.h"
#include "lib/config/eval_config.h"
#include "lib/config/falsify_config.h"
#include "lib/config/mpc_config.h"
#include "lib/config/td3_config.h"
#include "lib/config/train_config.h"
#include "lib/config/world_config.h"

namespace ecodrive {

struct ExperimentConfig {
  std::string name = "default";
  std::int64_t seed = 1;
  /// Directory of the real data (NGSIM, drive cycles); relative: from the current directory,
  /// else from the checkout (ResolveDataDir). Environment variable ECODRIVE_DATA_DIR overrides it.
  std::string data_dir = "../shared/data";
  WorldConfig world;
  MpcConfig mpc;
  Td3Config td3;
  TrainConfig train;
  EvalConfig eval;  ///< `ecodrive evaluate`
  CosimConfig cosim;  ///< `ecodrive cosim` (SUMO co-simulation)
  FalsifyConfig falsify;  ///< `ecodrive falsify`
  ControllersConfig controllers;  ///< parameters of the controllers that have some

  template <class V>
  void Visit(V& v) {
    v.Field("name", name);
    v.Field("seed", seed, NonNegative());
    v.Field("data_dir", data_dir);
    v.Field("world", world);
    v.Field("mpc", mpc);
    v.Field("td3", td3);
    v.Field("train", train);
    v.Field("eval", eval);
    v.Field("cosim", cosim);
    v.Field("falsify", falsify);
    v.Field("controllers", controllers);
  }
};

}  // namespace ecodrive
