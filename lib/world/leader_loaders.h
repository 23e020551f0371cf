#pragma once
/// @file Loaders of real leader (PV) profiles and leader/follower pairs. Every loader
/// resamples to τ by linear interpolation and throws DataError with file:line:column.

#include <cstdint>
#include <string>
#include <vector>

#include "lib/config/world_config.h"
#include "lib/world/csv_table.h"
#include "lib/world/leader_profile.h"

namespace ecodrive {

/// NGSIM car-following events (`event_id,k,t_s,spacing_m,v_follower_mps,dv_mps,v_leader_mps`):
/// one profile per event from v_leader_mps, id = event_id. Rows of an event must be
/// contiguous with strictly increasing t_s. A row whose speed changes by more than
/// accel_limit·Δt from the previous row (world.leader.accel_limit) is a DataError: a spike.
std::vector<LeaderProfile> LoadNgsimEventLeaders(const std::string& path, double tau,
                                                 double accel_limit = LeaderConfig{}.accel_limit);

/// One recorded leader/follower pair at the file's own sampling interval (0.1 s for NGSIM).
struct CarFollowingPair {
  int event_id = 0;
  std::vector<double> t_s;          ///< s, strictly increasing
  std::vector<double> gap_m;        ///< follower front to leader rear, m
  std::vector<double> v_follower;   ///< m/s
  std::vector<double> v_leader;     ///< m/s
};

/// The same events file as leader/follower pairs, for calibrating the follower's IDM T.
std::vector<CarFollowingPair> LoadNgsimEventPairs(const std::string& path);

/// The file name of recorded car-following segments contains this (`ecodrive cosim` with
/// cosim.record_leaders writes recorded_leaders_LABEL.csv per controller run).
constexpr const char* kRecordedLeadersFilePrefix = "recorded_leaders";

/// Recorded car-following segments (`segment,run,cav,leader,k,t_s,gap_m,v_cav_mps,v_leader_mps`;
/// run, cav, leader and k are read by people, not here): one profile per segment from
/// v_leader_mps, id = segment, source "recorded:FILE". Rows of a segment contiguous with
/// strictly increasing t_s; spikes beyond accel_limit rejected as for the events.
std::vector<LeaderProfile> LoadRecordedLeaders(const std::string& path, double tau,
                                               double accel_limit = LeaderConfig{}.accel_limit);

/// The same file as pairs, the recorded vehicle (the CAV) in the follower's place, at the
/// file's own sampling interval (the bound behind recorded leaders starts from its state).
std::vector<CarFollowingPair> LoadRecordedPairs(const std::string& path);

/// One vehicle of a raw NGSIM platoon, resampled to τ.
struct PlatoonVehicle {
  int pos_from_rear = 0;             ///< 0 = last car; j+1 leads j
  std::vector<double> speed;         ///< m/s
  std::vector<double> space_headway; ///< front-to-front to its leader, m
};

/// All vehicles of one platoon lane (sorted by pos_from_rear, common time span).
struct PlatoonLane {
  int lane = 0;
  std::vector<PlatoonVehicle> vehicles;
};

/// NGSIM platoons (`platoon_lane,pos_from_rear,k,t_s,v_mps,a_mps2,space_headway_m`), every
/// vehicle; consecutive triplets give real PV → middle → follower cases.
/// Speed spikes beyond accel_limit are rejected as for the events.
std::vector<PlatoonLane> LoadNgsimPlatoons(const std::string& path, double tau,
                                           double accel_limit = LeaderConfig{}.accel_limit);

/// The leader (max pos_from_rear) of each platoon lane as a profile, id = platoon_lane.
std::vector<LeaderProfile> LoadNgsimPlatoonLeaders(const std::string& path, double tau,
                                                   double accel_limit = LeaderConfig{}.accel_limit);

/// A drive cycle (`time_s,speed_mps`, any sampling), id = `id`; spikes rejected as above.
LeaderProfile LoadDriveCycle(const std::string& path, double tau, int id = 0,
                             double accel_limit = LeaderConfig{}.accel_limit);

/// A seeded synthetic leader: phases of cruise, acceleration, braking and stop-and-go,
/// driven by a jerk-limited speed tracker so that |a| ≤ max_accel / max_decel and
/// |jerk| ≤ max_jerk (up to the single step where the vehicle reaches standstill).
LeaderProfile GenerateSyntheticLeader(const SyntheticLeaderConfig& config, double tau,
                                      std::uint64_t seed, int id);

/// The pool a world draws its leaders from, as LeaderConfig describes it: the source
/// (synthetic: `pool_size` profiles seeded from `seed`, ids 0…), relative `file` under
/// `data_dir` (empty: the source's standard file), id selection (`ids`, in that order;
/// unknown ids throw; NGSIM events also by `split`), `stitch` (within stitch_accel_bound), the
/// spike check (accel_limit) and the window [window_start, window_start + window_length].
///
/// Source "pool" (training over many leaders): L = window_length. NGSIM events (those the
/// split keeps, in file order) are stitched, stitch_blend s at each junction, into
/// consecutive groups of at least L s, each cut to L; every other profile (drive cycle,
/// platoon leader, recorded segment, `pool_synthetic` synthetic profiles) is cut from window_start into
/// consecutive pieces of L s. A rest shorter than L is dropped (an episode never runs past
/// its leader). Profiles get ids 0, 1, … and a `source` naming file and part.
LeaderPool LoadLeaderPool(const LeaderConfig& config, const std::string& data_dir, double tau,
                          std::uint64_t seed);

/// The leader source of a data file from its path: a file named …recorded_leaders… →
/// "recorded" (wherever it is), drive_cycles/… → "drive_cycle", …platoons… →
/// "ngsim_platoons", …events… → "ngsim_events"; throws otherwise.
LeaderSource LeaderSourceOfPath(const std::string& relative_path);

/// The file LoadLeaderPool reads for this config (empty for synthetic and pool).
std::string LeaderFilePath(const LeaderConfig& config, const std::string& data_dir);

}  // namespace ecodrive
