// The ring's wave measures and the fleet energy against hand calculations.
#include <gtest/gtest.h>

#include <cmath>

#include "lib/cosim/fleet_energy.h"
#include "lib/cosim/ring_measures.h"

namespace ecodrive::cosim {
namespace {

// Two steps of two vehicles on a 100 m ring (τ = 0.5 s): speeds {1, 3} then {2, 2}.
// Per-step std (1/N): 1 and 0, mean 0.5 m/s; mean speed 2 m/s; throughput 2 · 2 / 100 · 3600
// = 144 veh/h; vehicle b decelerates at −2 m/s² (one braking event beyond 1 m/s²), a
// accelerates at +2 m/s².
TEST(RingWaveMeasures, StdMeanThroughputAndBrakingByHand) {
  const EnergyModel model;
  RingWaveMeasures m(model, 0.5, 100.0, 1.0, {"b"});
  m.AddStep({{"a", 1.0, 10.0}, {"b", 3.0, 20.0}});
  m.AddStep({{"a", 2.0, 10.75}, {"b", 2.0, 21.25}});
  const RingMeasures r = m.Result();
  EXPECT_EQ(r.steps, 2);
  EXPECT_NEAR(r.velocity_std, 0.5, 1e-12);
  EXPECT_NEAR(r.mean_speed, 2.0, 1e-12);
  EXPECT_NEAR(r.throughput_veh_h, 144.0, 1e-9);
  EXPECT_EQ(r.braking_events, 1);
  EXPECT_EQ(r.cav_braking_events, 1);
  // Energy: one transition each, P(v_k, a_k) τ over the odometer difference.
  const double e_a = model.Power(1.0, 2.0) * 0.5, e_b = model.Power(3.0, -2.0) * 0.5;
  EXPECT_NEAR(r.human_kj_per_km, e_a / 0.75, 1e-9);
  EXPECT_NEAR(r.cav_kj_per_km, e_b / 1.25, 1e-9);
  EXPECT_NEAR(r.fleet_kj_per_km, (e_a + e_b) / 2.0, 1e-9);
}

// A braking event is counted at its onset only: −2, −2, +0, −2 m/s² gives two events.
TEST(RingWaveMeasures, BrakingEventsCountOnsets) {
  RingWaveMeasures m(EnergyModel(), 0.5, 100.0, 1.0, {});
  for (double v : {5.0, 4.0, 3.0, 3.0, 2.0}) m.AddStep({{"a", v, 0.0}});
  EXPECT_EQ(m.Result().braking_events, 2);
  EXPECT_TRUE(std::isnan(m.Result().cav_kj_per_km));
}

TEST(RingWaveMeasures, RejectsAChangingFleet) {
  RingWaveMeasures m(EnergyModel(), 0.5, 100.0, 1.0, {});
  m.AddStep({{"a", 1.0, 0.0}, {"b", 1.0, 0.0}});
  EXPECT_THROW(m.AddStep({{"a", 1.0, 0.5}}), std::invalid_argument);
}

// A vehicle's first record only starts its account; a vehicle seen once has none.
TEST(FleetEnergy, SumsEveryVehicleFromItsSecondRecord) {
  const EnergyModel model;
  FleetEnergy f(model, 0.5);
  f.Record("x", 10.0, 100.0);
  f.Record("y", 0.0, 0.0);
  f.Record("x", 11.0, 105.25);
  EXPECT_NEAR(f.Of("x").energy_J, model.Power(10.0, 2.0) * 0.5, 1e-9);
  EXPECT_NEAR(f.Of("x").distance_m, 5.25, 1e-12);
  EXPECT_EQ(f.Of("y").distance_m, 0.0);
  EXPECT_EQ(f.Of("z").energy_J, 0.0);
  EXPECT_NEAR(f.Total().KjPerKm(), model.Power(10.0, 2.0) * 0.5 / 5.25, 1e-9);
}

}  // namespace
}  // namespace ecodrive::cosim
