// Numerical stress of the DEM engine (dem_reference/engine.h) with extreme but valid settings
// shear moduli from 1e5 to 1e11 Pa, time_step_safety at both ends of (0, 1], huge and
// tiny gravity, particles spread over astronomical distances, coincident particles. The contract
// of DemAdvance: every run either completes with a finite state, or stops with a named status
// (kExcessiveOverlap, kNonFinite) and a message; never a NaN in a state reported as ok, never more
// steps than asked, never a hang. The scenes are a handful of particles and a few thousand steps,
// so the whole file runs in well under a second (a few seconds under ASan).
#include "dem_reference/engine.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "common/error.h"

namespace burrow::dem {
namespace {

constexpr double kR = 1e-3;  // [m] grain radius

// every number a caller reads after the run
bool StateFinite(const DemState& s) {
  auto all = [](const std::vector<double>& v) {
    for (double x : v)
      if (!std::isfinite(x)) return false;
    return true;
  };
  return all(s.x) && all(s.y) && all(s.z) && all(s.vx) && all(s.vy) && all(s.vz) && all(s.fx) && all(s.fy) &&
         all(s.fz) && all(s.wx) && all(s.wy) && all(s.wz) && all(s.tx) && all(s.ty) && all(s.tz) &&
         std::isfinite(s.time);
}

bool EnergyFinite(const DemEnergy& e) {
  bool ok = std::isfinite(e.kinetic) && std::isfinite(e.gravitational) && std::isfinite(e.elastic);
  for (int k = 0; k < 3; ++k) ok = ok && std::isfinite(e.momentum[k]) && std::isfinite(e.angular_momentum[k]);
  return ok;
}

// checks the contract on one finished DemAdvance call; `what` names the case in failures
void ExpectContract(const DemModel& m, const DemState& s, const DemSummary& sum, std::int64_t n_steps,
                    const std::string& what) {
  SCOPED_TRACE(what + ": " + sum.BriefReport());
  EXPECT_LE(sum.steps, n_steps);
  EXPECT_GE(sum.steps, 0);
  EXPECT_TRUE(std::isfinite(sum.wall_time));
  EXPECT_LT(sum.wall_time, 20.0) << "bounded steps must take bounded time";
  switch (sum.status) {
    case DemStatus::kOk:
      EXPECT_EQ(sum.steps, n_steps);
      EXPECT_TRUE(sum.message.empty());
      EXPECT_TRUE(StateFinite(s)) << "status ok with a non-finite state";
      EXPECT_TRUE(std::isfinite(sum.max_overlap_ratio));
      EXPECT_LE(sum.max_overlap_ratio, m.spec.max_overlap_ratio);
      EXPECT_TRUE(EnergyFinite(ComputeEnergy(m, s)));
      break;
    case DemStatus::kExcessiveOverlap:
      EXPECT_NE(sum.message.find("overlap"), std::string::npos) << sum.message;
      break;
    case DemStatus::kNonFinite:
      EXPECT_NE(sum.message.find("non-finite"), std::string::npos) << sum.message;
      break;
    case DemStatus::kStoppedByObserver:
      ADD_FAILURE() << "no observer was given";
      break;
  }
}

DemSpec ColumnSpec(double G, double safety, double gz) {
  DemSpec s;
  s.grain = MaterialFromShearModulus(G, 0.19, 2650.0, 0.5, 0.275);
  s.wall = MaterialFromShearModulus(std::max(G, 74e9), 0.265, 8050.0, 0.5, 0.35);
  s.r_min = 0.8 * kR;
  s.r_max = kR;
  s.gravity[2] = gz;
  s.time_step_safety = safety;
  s.planes.push_back(PlaneWall{{0, 0, 0}, {0, 0, 1}});
  s.cylinders.push_back(CylinderWall{0.0, 0.0, 4.0 * kR});
  return s;
}

// eight polydisperse grains dropped into a narrow chamber, a little apart, with small random
// velocities: contacts with the floor, the cylinder and each other
DemState Column(const DemModel& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  DemState s;
  for (int i = 0; i < 8; ++i) {
    double r = m.spec.r_min + (m.spec.r_max - m.spec.r_min) * 0.5 * (1.0 + u(rng));
    double x = (i % 2 ? 1.2 : -1.2) * kR + 0.1 * kR * u(rng), y = 0.1 * kR * u(rng);
    AddParticle(m, s, x, y, kR + 2.1 * kR * (i / 2), r, 0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng));
  }
  return s;
}

// shear modulus x time-step safety x gravity: every combination keeps the contract, and the
// engine's normal regime (G >= 1e7 Pa, safety <= 0.2, |g| <= 100 m/s2) completes
TEST(DemStress, StiffnessTimeStepAndGravityExtremesEndOkOrNamed) {
  const double moduli[] = {1e5, 1e7, 1e9, 1e11};               // [Pa] soft rubber to tungsten carbide
  const double safeties[] = {1e-3, 0.2, 1.0};                   // [-] bounds of (0, 1] and the default
  const double gravities[] = {0.0, -1e-12, -9.81, -100.0, -1e6};  // [m/s2]
  const std::int64_t n_steps = 1500;
  int ok = 0, stopped = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (double G : moduli)
    for (double safety : safeties)
      for (double gz : gravities) {
        DemModel m = BuildDemModel(ColumnSpec(G, safety, gz));
        DemState s = Column(m, 7);
        DemWorkspace ws;
        DemRunOptions o;
        o.n_steps = n_steps;
        o.threads = 1;
        DemSummary sum = DemAdvance(m, s, ws, o);
        std::string what = "G = " + FormatValue(G) + " Pa, safety " + FormatValue(safety) + ", g_z = " +
                           FormatValue(gz) + " m/s2";
        ExpectContract(m, s, sum, n_steps, what);
        if (G >= 1e7 && safety <= 0.2 && std::fabs(gz) <= 100.0) {
          EXPECT_EQ(sum.status, DemStatus::kOk) << what << ": " << sum.BriefReport();
        }
        (sum.status == DemStatus::kOk ? ok : stopped)++;
      }
  // the grid reaches both outcomes: the extremes are extreme enough to stop some runs
  EXPECT_GT(ok, 0);
  EXPECT_GT(stopped, 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
}

// a run that stopped stays stopped: calling DemAdvance again on the state it left does not turn
// a NaN state into an ok one
TEST(DemStress, AStoppedRunDoesNotResumeAsOk) {
  DemModel m = BuildDemModel(ColumnSpec(1e5, 1.0, -1e6));
  DemState s = Column(m, 3);
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 2000;
  DemSummary first = DemAdvance(m, s, ws, o);
  ASSERT_NE(first.status, DemStatus::kOk) << first.BriefReport();
  for (int k = 0; k < 3; ++k) {
    DemSummary again = DemAdvance(m, s, ws, o);
    ExpectContract(m, s, again, o.n_steps, "call " + std::to_string(k + 2) + " after a stop");
  }
}

// extremes of gravity for one particle on the floor: tiny (subnormal products m g) and huge
TEST(DemStress, OneGrainUnderTinyAndHugeGravity) {
  for (double gz : {-1e-300, -4.9e-324, -1e3, -1e8, -1e12, 1e12}) {
    DemSpec spec = ColumnSpec(32e9, 0.2, gz);
    DemModel m = BuildDemModel(spec);
    DemState s;
    AddParticle(m, s, 0.0, 0.0, kR, kR);  // resting on the floor, on the cylinder's axis
    DemWorkspace ws;
    DemRunOptions o;
    o.n_steps = 3000;
    DemSummary sum = DemAdvance(m, s, ws, o);
    ExpectContract(m, s, sum, o.n_steps, "g_z = " + FormatValue(gz) + " m/s2");
    if (std::fabs(gz) <= 1e3) {
      EXPECT_EQ(sum.status, DemStatus::kOk) << sum.BriefReport();
    }
  }
}

// particles spread over huge distances (valid: the spec bounds radii, not positions) make the
// cell grid's bounding box enormous; the grid must stay bounded (4 N + 64 cells) without integer
// overflow, and the far particles interact with nobody
TEST(DemStress, ParticlesSpreadOverHugeDistances) {
  for (double L : {1e3, 1e8, 1e15, 1e100, 1e300}) {
    DemSpec spec;
    spec.gravity[2] = 0.0;
    DemModel m = BuildDemModel(spec);
    DemState s;
    AddParticle(m, s, 0.0, 0.0, 0.0, kR, 0.1, 0.0, 0.0);
    AddParticle(m, s, 2.0 * kR + 1e-5, 0.0, 0.0, kR, -0.1, 0.0, 0.0);  // a pair about to collide
    AddParticle(m, s, L, L, L, kR);
    AddParticle(m, s, -L, L, -L, kR);
    DemWorkspace ws;
    DemRunOptions o;
    o.n_steps = 500;
    DemSummary sum = DemAdvance(m, s, ws, o);
    ExpectContract(m, s, sum, o.n_steps, "spread L = " + FormatValue(L) + " m");
    EXPECT_EQ(sum.status, DemStatus::kOk) << sum.BriefReport();
    EXPECT_LE(ws.cell_start.size(), size_t(4 * s.size() + 64 + 1));
    // the pair collided and rebounded; the far particles did not move
    EXPECT_LT(s.vx[0], 0.0);
    EXPECT_GT(s.vx[1], 0.0);
    EXPECT_EQ(s.x[2], L);
    EXPECT_EQ(s.vx[3], 0.0);
  }
}

// two grains at the same point: the contact normal is undefined; the run must stop with a name
TEST(DemStress, CoincidentGrainsStopWithANamedStatus) {
  DemModel m = BuildDemModel(DemSpec{});
  DemState s;
  AddParticle(m, s, 0.0, 0.0, 0.0, kR);
  AddParticle(m, s, 0.0, 0.0, 0.0, kR);
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 10;
  DemSummary sum = DemAdvance(m, s, ws, o);
  ExpectContract(m, s, sum, o.n_steps, "coincident grains");
  // caught by the set-up evaluation, before any step
  EXPECT_EQ(sum.status, DemStatus::kExcessiveOverlap) << sum.BriefReport();
  EXPECT_NE(sum.message.find("at the start"), std::string::npos) << sum.message;
  EXPECT_EQ(sum.steps, 0);
}

}  // namespace
}  // namespace burrow::dem
