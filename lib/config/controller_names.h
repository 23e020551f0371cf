#pragma once
/// @file The names of the controllers that other code names: config defaults (eval/cosim
/// controller lists, train.algorithm), the paper's reference table and the baselines of the
/// reports. What a controller is (certified, needs a policy, its factory) is the registry's
/// business (lib/control/controller_registry.cc); a controller nobody refers to by name
/// needs no constant here.

namespace ecodrive::controller_names {

inline constexpr char kIdm[] = "idm";          ///< a human driver (IDM) in the CAV slot
inline constexpr char kRmpc[] = "rmpc";        ///< the tube MPC alone
inline constexpr char kRmpcRl[] = "rmpc_rl";   ///< a policy certified by the tube MPC
inline constexpr char kRl[] = "rl";            ///< a policy, unfiltered

}  // namespace ecodrive::controller_names
