#include "lib/falsify/leader_families.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace ecodrive {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kStopAndGoCycles = 3;
constexpr int kPiecewiseSegments = 12;

int Steps(const LeaderBounds& b) { return static_cast<int>(std::lround(b.duration / b.tau)); }

double Theta(const std::vector<double>& theta, std::size_t i) { return std::clamp(theta.at(i), 0.0, 1.0); }

/// The next speed after commanding `a` at speed v: a clipped to the bounds, the speed to
/// [0, speed_max], then nudged by ulps until (v_next − v)/τ (LeaderProfile::FromSpeeds's
/// acceleration) lies inside the bounds in floating point too.
double NextSpeed(double v, double a, const LeaderBounds& b) {
  a = std::clamp(a, -b.decel_max, b.accel_max);
  double next = std::clamp(v + b.tau * a, 0.0, b.speed_max);
  while ((next - v) / b.tau < -b.decel_max) next = std::nextafter(next, b.speed_max);
  while ((next - v) / b.tau > b.accel_max) next = std::nextafter(next, 0.0);
  return next;
}

/// Speeds from a command that may depend on the step and the current speed.
std::vector<double> Integrate(double v0, const LeaderBounds& b, const std::function<double(int, double)>& command) {
  const int n = Steps(b);
  std::vector<double> v(static_cast<std::size_t>(n) + 1);
  v[0] = std::clamp(v0, 0.0, b.speed_max);
  for (int k = 0; k < n; ++k) v[k + 1] = NextSpeed(v[k], command(k, v[k]), b);
  return v;
}

/// Phases of a stop-and-go cycle, run as a state machine on the current speed.
class StopAndGo {
 public:
  StopAndGo(const std::vector<double>& theta, const LeaderBounds& b) : b_(b) {
    for (int c = 0; c < kStopAndGoCycles; ++c) {
      const std::size_t o = static_cast<std::size_t>(5 * c);
      Cycle cy;
      cy.cruise_steps = static_cast<int>(std::lround(10.0 * Theta(theta, o) / b.tau));
      cy.decel = b.decel_max * (0.3 + 0.7 * Theta(theta, o + 1));
      cy.stand_steps = static_cast<int>(std::lround(5.0 * Theta(theta, o + 2) / b.tau));
      cy.accel = b.accel_max * (0.2 + 0.8 * Theta(theta, o + 3));
      cy.target = b.speed_max * Theta(theta, o + 4);
      cycles_.push_back(cy);
    }
  }

  double Command(double v) {
    while (cycle_ < static_cast<int>(cycles_.size())) {
      const Cycle& c = cycles_[static_cast<std::size_t>(cycle_)];
      switch (phase_) {
        case 0:  // cruise
          if (in_phase_++ < c.cruise_steps) return 0.0;
          break;
        case 1:  // brake to standstill
          if (v > 0.0) return -c.decel;
          break;
        case 2:  // stand
          if (in_phase_++ < c.stand_steps) return 0.0;
          break;
        default:  // accelerate to the target speed
          if (v < c.target) return std::min(c.accel, (c.target - v) / b_.tau);
          break;
      }
      in_phase_ = 0;
      if (++phase_ == 4) {
        phase_ = 0;
        ++cycle_;
      }
    }
    return 0.0;  // after the last cycle: cruise
  }

 private:
  struct Cycle {
    int cruise_steps = 0, stand_steps = 0;
    double decel = 0.0, accel = 0.0, target = 0.0;
  };
  LeaderBounds b_;
  std::vector<Cycle> cycles_;
  int cycle_ = 0, phase_ = 0, in_phase_ = 0;
};

}  // namespace

int FamilyParameterCount(const std::string& family) {
  if (family == "stop_and_go") return 5 * kStopAndGoCycles;
  if (family == "oscillation") return 4;
  if (family == "hard_stop") return 3;
  if (family == "random_piecewise") return 2 * kPiecewiseSegments;
  throw std::invalid_argument("unknown leader profile family '" + family +
                              "' (known: stop_and_go, oscillation, hard_stop, random_piecewise)");
}

std::vector<double> IntegrateWithinBounds(double v0, const std::vector<double>& accel_command,
                                          const LeaderBounds& bounds) {
  return Integrate(v0, bounds, [&](int k, double) {
    return static_cast<std::size_t>(k) < accel_command.size() ? accel_command[static_cast<std::size_t>(k)] : 0.0;
  });
}

LeaderProfile MakeFamilyProfile(const std::string& family, const std::vector<double>& theta, double v0,
                                const LeaderBounds& b, int id) {
  if (static_cast<int>(theta.size()) != FamilyParameterCount(family))
    throw std::invalid_argument("leader family '" + family + "' takes " +
                                std::to_string(FamilyParameterCount(family)) + " parameters, got " +
                                std::to_string(theta.size()));
  std::vector<double> speeds;
  if (family == "stop_and_go") {
    StopAndGo machine(theta, b);
    speeds = Integrate(v0, b, [&](int, double v) { return machine.Command(v); });
  } else if (family == "hard_stop") {
    const double start = b.hard_stop_speed_min + (b.speed_max - b.hard_stop_speed_min) * Theta(theta, 0);
    const int cruise_steps = static_cast<int>(std::lround(15.0 * Theta(theta, 1) / b.tau));
    const double decel = b.decel_max * (0.5 + 0.5 * Theta(theta, 2));
    speeds = Integrate(start, b, [&](int k, double) { return k < cruise_steps ? 0.0 : -decel; });
  } else if (family == "oscillation") {
    const double mean = b.speed_max * Theta(theta, 0);
    const double amplitude = 15.0 * Theta(theta, 1);
    const double period = 2.0 + 28.0 * Theta(theta, 2);
    const double phase = 2.0 * kPi * Theta(theta, 3);
    auto target = [&](int k) {
      return std::clamp(mean + amplitude * std::sin(2.0 * kPi * b.tau * k / period + phase), 0.0, b.speed_max);
    };
    speeds = Integrate(target(0), b, [&](int k, double v) { return (target(k + 1) - v) / b.tau; });
  } else {  // random_piecewise
    std::vector<double> command;
    for (int j = 0; j < kPiecewiseSegments; ++j) {
      const double a = -b.decel_max + (b.decel_max + b.accel_max) * Theta(theta, static_cast<std::size_t>(2 * j));
      const double seconds = 0.5 + 7.5 * Theta(theta, static_cast<std::size_t>(2 * j + 1));
      command.insert(command.end(), static_cast<std::size_t>(std::lround(seconds / b.tau)), a);
    }
    speeds = IntegrateWithinBounds(v0, command, b);
  }
  return LeaderProfile::FromSpeeds(id, "falsify:" + family, b.tau, std::move(speeds));
}

}  // namespace ecodrive
