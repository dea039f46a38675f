// Bed preparation (dem_reference/bed.h): insertion without overlap, settling under gravity, and the
// settled column's vertical stress against rho_b g (h - z) in a frictionless chamber, at two gravities.
#include "dem_reference/bed.h"

#include <gtest/gtest.h>

#include <cmath>

namespace burrow::dem {
namespace {

constexpr double kRc = 6e-3;  // [m] chamber radius (6 mean grain radii: a small, fast column)

// soft grains (G = 50 MPa) so the column settles in ~1e4 steps; frictionless grains and walls so
// the wall carries no vertical load and sigma_zz(z) = weight above / area
DemModel ColumnModel(double g) {
  DemSpec s;
  s.grain = MaterialFromShearModulus(50e6, 0.19, 2650.0, 0.3, 0.0);
  s.wall = MaterialFromShearModulus(50e6, 0.19, 2650.0, 0.3, 0.0);
  s.r_min = 0.8e-3;
  s.r_max = 1.2e-3;
  s.gravity[2] = -g;
  s.rotation_free = false;
  s.planes.push_back(PlaneWall{{0, 0, 0}, {0, 0, 1}});
  s.cylinders.push_back(CylinderWall{0.0, 0.0, kRc});
  return BuildDemModel(s);
}

TEST(Bed, InsertionDoesNotOverlap) {
  DemModel m = ColumnModel(9.81);
  BedSpec b;
  b.n_particles = 300;
  b.chamber_radius = kRc;
  DemState s = InsertColumn(m, b);
  ASSERT_EQ(s.size(), 300);
  for (int i = 0; i < s.size(); ++i) {
    EXPECT_LE(std::hypot(s.x[i], s.y[i]) + s.radius[i], kRc * (1 + 1e-12));
    EXPECT_GE(s.z[i] - s.radius[i], 0.0);
    for (int j = 0; j < i; ++j) {
      double d = std::sqrt(std::pow(s.x[i] - s.x[j], 2) + std::pow(s.y[i] - s.y[j], 2) + std::pow(s.z[i] - s.z[j], 2));
      ASSERT_GE(d, s.radius[i] + s.radius[j]);
    }
  }
}

// Janssen without friction is hydrostatic: sigma_zz = rho_b g (h - z). In static equilibrium with
// frictionless walls the contacts crossing a level carry the weight above it, so what this checks
// is that the bed has come to rest (force balance) and is uniformly dense (weight above = rho_b g A
// (h - z)): the stress then grows linearly with depth. Measured ratios 1.013-1.029 at both
// gravities; band 5% at heights of 20-60% of the bed height (above 0.6 h the level is within ~3
// grain diameters of the rough top: 1.05-1.07 measured at 0.75 h). The band covers the layering near the
// floor and the wall (chamber only 6 grain radii wide), the core slab used for rho_b and the
// surface height of a rough top defined by mass / (rho_b A). Also sigma / g is compared between
// the two gravities (Hertz contacts: the packing hardly depends on g at these overlaps): measured
// within 1%, band 5%. The run is deterministic (one thread below 256 particles per thread).
TEST(Bed, SettledColumnStressIsHydrostaticAtTwoGravities) {
  double shape[2][3];
  int n = 0;
  for (double g : {9.81, 1.62}) {  // 1 g and the Moon; 15 g did not settle with these soft grains (not investigated yet)
    DemModel m = ColumnModel(g);
    BedSpec b;
    b.n_particles = 400;
    b.chamber_radius = kRc;
    b.ke_ratio_stop = 1e-6;
    b.insertion_fraction = 0.35;
    DemState s = InsertColumn(m, b);
    DemWorkspace ws;
    BedSummary sum = SettleColumn(m, b, s, ws);
    ASSERT_TRUE(sum.settled) << sum.run.BriefReport() << " ke ratio " << sum.ke_ratio;
    std::printf("g %.2f: %lld steps (%.2f s wall), rho_b %.0f kg/m3, porosity %.3f, h %.4f m, Z %.2f\n", g,
                (long long)sum.run.steps, sum.run.wall_time, sum.bulk_density, sum.porosity, sum.bed_height,
                sum.coordination);
    EXPECT_GT(sum.porosity, 0.3);
    EXPECT_LT(sum.porosity, 0.5);
    std::vector<double> z;
    for (double f : {0.2, 0.4, 0.6}) z.push_back(f * sum.bed_height);
    std::vector<double> sigma = VerticalStressProfile(m, s, kRc, z);
    for (size_t q = 0; q < z.size(); ++q) {
      double expect = sum.bulk_density * g * (sum.bed_height - z[q]);
      std::printf("  z/h %.2f: sigma_zz %.2f Pa, rho_b g (h - z) %.2f Pa, ratio %.3f\n", z[q] / sum.bed_height,
                  sigma[q], expect, sigma[q] / expect);
      EXPECT_NEAR(sigma[q] / expect, 1.0, 0.05) << g << " " << q;
      shape[n][q] = sigma[q] / g;
    }
    ++n;
  }
  for (int q = 0; q < 3; ++q) EXPECT_NEAR(shape[1][q] / shape[0][q], 1.0, 0.05) << q;
}

// the static stress comes from the contact law: two grains on a vertical line, overlapping by delta,
// carry the elastic Hertz force 4/3 E* sqrt(R*) delta^3/2 across a level between their centres and
// nothing across a level above both; 1e-12: the law evaluated in another order
TEST(Bed, VerticalStressIsTheHertzForceOverTheArea) {
  DemModel m = ColumnModel(9.81);
  const double r = 1e-3, delta = 2e-6;
  DemState s;
  AddParticle(m, s, 0.0, 0.0, 2.0 * r, r);
  AddParticle(m, s, 0.0, 0.0, 4.0 * r - delta, r);
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 0;  // builds the contact list
  ASSERT_EQ(DemAdvance(m, s, ws, o).status, DemStatus::kOk);
  std::vector<double> sigma = VerticalStressProfile(m, s, kRc, {3.0 * r, 5.0 * r});
  const double F = 4.0 / 3.0 * m.grain.E_eff * std::sqrt(0.5 * r) * std::pow(delta, 1.5);
  const double expect = F / (M_PI * kRc * kRc);
  EXPECT_NEAR(sigma[0], expect, 1e-12 * expect);
  EXPECT_EQ(sigma[1], 0.0);
}

}  // namespace
}  // namespace burrow::dem
