#include "lib/world/energy.h"

#include <limits>

namespace ecodrive {

EnergyModel::EnergyModel(const EnergyConfig& c) {
  const double p[4][3] = {{c.p00, c.p01, c.p02},
                          {c.p10, c.p11, c.p12},
                          {c.p20, c.p21, c.p22},
                          {c.p30, c.p31, c.p32}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) p_[i][j] = p[i][j];
}

double EnergyAccount::KjPerKm() const {
  if (!(distance_m > 1e-9)) return std::numeric_limits<double>::quiet_NaN();
  return energy_J / distance_m;
}

}  // namespace ecodrive
