#pragma once
/// @file The names of the controllers: the keys of the descriptor table
/// (lib/control/controller_table.cc) and of the factories (controller_registry.cc), and what
/// other code names (config defaults of the eval/cosim controller lists and train.algorithm,
/// the paper's reference table, the baselines of the reports). What a controller is
/// (certified, needs a policy) is the table's business.

namespace ecodrive::controller_names {

inline constexpr char kIdm[] = "idm";          ///< a human driver (IDM) in the CAV slot
inline constexpr char kRmpc[] = "rmpc";        ///< the tube MPC alone
inline constexpr char kRmpcRl[] = "rmpc_rl";   ///< a policy certified by the tube MPC
inline constexpr char kRl[] = "rl";            ///< a policy, unfiltered
inline constexpr char kFollowerStopper[] = "follower_stopper";            ///< Stern et al. 2018
inline constexpr char kRmpcFollowerStopper[] = "rmpc_follower_stopper";   ///< … certified
inline constexpr char kAdversarialMax[] = "adversarial_max";              ///< certified u_L = u_max
inline constexpr char kAdversarialRandom[] = "adversarial_random";        ///< certified u_L uniform in U
inline constexpr char kPiSaturation[] = "pi_saturation";                  ///< Stern et al. 2018
inline constexpr char kRmpcPiSaturation[] = "rmpc_pi_saturation";         ///< … certified

}  // namespace ecodrive::controller_names
