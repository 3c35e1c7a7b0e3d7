// The trunk sled's target (issue 8), one definition for the DEM bed's test and the
// resistive-force pit's: a lying trunk launched at (5, -4) m/s, as a trunk lands after the feet.
// Stopping from 5 m/s within 1 m takes a mean 1.3 g, which the inertial drag rho C v^2 h w gives at
// a sinkage of 5 cm: it should sink 3-8 cm and stop within 0.6-1.0 m, each within a factor of 1.5,
// and not bounce (under 0.5 m/s up).
#pragma once

#include <gtest/gtest.h>

namespace longjump::sim {

inline void expect_sled_meets_its_target(bool stopped, double deepest_m, double distance_m,
                                         double rebound_mps) {
  EXPECT_TRUE(stopped);
  EXPECT_GE(deepest_m, 0.03 / 1.5);
  EXPECT_LE(deepest_m, 0.08 * 1.5);
  EXPECT_GE(distance_m, 0.6 / 1.5);
  EXPECT_LE(distance_m, 1.0 * 1.5);
  EXPECT_LT(rebound_mps, 0.5);
}

}  // namespace longjump::sim
