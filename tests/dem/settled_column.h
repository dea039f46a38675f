// Test helper: a column of grains inserted and settled under the model's gravity on one thread
// (dem_reference/bed.h), with the height of its highest grain top. Shared by the probe tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "dem_reference/bed.h"

namespace burrow::dem {

struct SettledColumnBed {
  DemState state;
  double surface = 0.0;  ///< [m] height of the highest grain top
};

/// `n` grains in a chamber of radius [m], insertion seed, settled to E_kin / (M g d) < 1e-5.
inline SettledColumnBed SettleTestColumn(const DemModel& m, int n, double chamber_radius, unsigned seed) {
  BedSpec b;
  b.n_particles = n;
  b.chamber_radius = chamber_radius;
  b.seed = seed;
  b.ke_ratio_stop = 1e-5;
  SettledColumnBed out;
  out.state = InsertColumn(m, b);
  DemWorkspace ws;
  BedSummary sum = SettleColumn(m, b, out.state, ws, 1);
  EXPECT_TRUE(sum.settled) << sum.run.BriefReport();
  std::printf("bed: %d grains, %s\n", out.state.size(), sum.run.BriefReport().c_str());
  for (int i = 0; i < out.state.size(); ++i) out.surface = std::max(out.surface, out.state.z[i] + out.state.radius[i]);
  return out;
}

}  // namespace burrow::dem
