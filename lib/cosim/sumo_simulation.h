#pragma once
/// @file The one place that talks to SUMO: libsumo in-process, headless, started with the
/// world's τ and the ballistic update, so that SUMO moves a vehicle commanded to speed
/// v + u τ exactly like the double integrator x(k+1) = A x(k) + B u (SPEC §2).
///
/// Gaps are bumper to bumper. libsumo's getLeader(ego) returns the leader's back minus
/// (ego's front + ego's minGap), and getFollower(ego) the ego's back minus (the follower's
/// front + the follower's minGap); Leader()/Follower() add the minGap back, so
/// Neighbour::gap is s_pc (resp. s_ch) of SPEC §2 whatever the vTypes' minGap.

#include <cstdint>
#include <string>
#include <vector>

namespace ecodrive::cosim {

struct SumoStartOptions {
  std::string network;      ///< .net.xml
  std::string routes;       ///< .rou.xml
  double step_length = 0.5; ///< τ, s
  std::int64_t seed = 1;
  double end_time_s = 0.0;  ///< 0: no end (the caller stops stepping)
  std::string log_file;     ///< SUMO's messages, warnings and errors
  /// Leader(): measure the gap to a leader on a junction-internal lane along the lanes when
  /// libsumo clamps it (cosim.exact_junction_gaps); false: libsumo's clamped value.
  bool exact_junction_gaps = false;
};

/// A leader or follower as seen from a vehicle: id "" = none within the look-ahead.
struct Neighbour {
  std::string id;
  double gap = 0.0;  ///< bumper to bumper, m
};

/// One SUMO collision of the last step.
struct SumoCollision {
  std::string collider;  ///< the vehicle that drove into the other (the follower)
  std::string victim;
};

/// A running libsumo simulation (teleports off, collisions reported and kept: the vehicles
/// continue). libsumo is one global simulation per process, so at most one instance may
/// exist at a time; a new one may be started after the previous one is destroyed.
class SumoSimulation {
 public:
  /// @throws std::runtime_error if another instance is alive or SUMO refuses the inputs
  explicit SumoSimulation(const SumoStartOptions& options);
  ~SumoSimulation();
  SumoSimulation(const SumoSimulation&) = delete;
  SumoSimulation& operator=(const SumoSimulation&) = delete;

  /// Advances one step; afterwards Departed/Arrived/Collisions describe that step.
  void Step();
  double Time() const;
  std::vector<std::string> Departed() const;
  std::vector<std::string> Arrived() const;
  std::vector<SumoCollision> Collisions() const;
  /// Vehicles in the network now.
  std::vector<std::string> Vehicles() const;
  /// Vehicles loaded but not inserted yet plus those running (SUMO's min expected number).
  int Expected() const;
  int Teleports() const;  ///< teleports that started in the last step

  std::string Type(const std::string& id) const;
  double Speed(const std::string& id) const;
  double Acceleration(const std::string& id) const;  ///< of the last step, m/s²
  double Odometer(const std::string& id) const;      ///< distance driven, m
  double Length(const std::string& id) const;
  std::string Lane(const std::string& id) const;
  double LanePosition(const std::string& id) const;  ///< front bumper along the lane, m
  double LaneSpeedLimit(const std::string& id) const;

  /// Nearest leader on the vehicle's lane and its continuation within `lookahead` m. libsumo
  /// reports a leader on a junction-internal lane (the ego not on it) at a distance of at
  /// least 0, a gap of at least minGap; with exact_junction_gaps such a leader's gap is
  /// measured along the lanes' links instead (std::runtime_error if they do not reach its lane).
  Neighbour Leader(const std::string& id, double lookahead) const;
  /// Nearest follower within `lookback` m (on merging lanes: the one that would reach it first).
  Neighbour Follower(const std::string& id, double lookback) const;

  /// The project drives this vehicle: SUMO's speed checks off (speed mode 0) and no lane
  /// changes of its own (lane change mode 0), so it is a pure car follower.
  void TakeControl(const std::string& id);
  /// No lane changes of its own (its speed stays SUMO's).
  void DisableLaneChanges(const std::string& id);
  /// The vehicle's speed at the end of the next step (exact with speed mode 0); < 0: SUMO's own.
  void CommandSpeed(const std::string& id, double speed);
  /// Overwrites the speed the last step ended with (and the acceleration reported for it);
  /// SUMO's next step starts from it (its position is not changed).
  void OverwriteSpeed(const std::string& id, double speed, double acceleration);
  /// Moves the vehicle to `lane` with its front at `position` (a lane change within one step).
  void MoveTo(const std::string& id, const std::string& lane, double position);
  double LaneLength(const std::string& lane) const;

 private:
  static bool alive_;
  bool exact_junction_gaps_ = false;
};

}  // namespace ecodrive::cosim
