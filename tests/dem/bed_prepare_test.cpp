// Bed preparation from a scene (dem_reference/bed_prepare.h, bed.h): PRM zone insertion, the
// measurements on a known packing, the bed key, settling with checkpoint/resume, and the
// frictionless settled column against rho_b g z (including the 15 g case that failed before the
// deposition speed cap).
#include "dem_reference/bed_prepare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "common/scene.h"
#include "dem_reference/bed_io.h"

namespace burrow::dem {
namespace {

// a tiny bed: 35 mm chamber and bed (0.05 x 0.7 m), two PRM zones of 4.2 and 6.3 mm grains
// (~250 particles), G x 1e-3 (allowed up to 15 g: estimated floor overlap 0.4% there)
std::string TinyScene(const std::string& extra = "") {
  return "[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\n"
         "stiffness_scale = 1e-3\ninsertion_fraction = 0.3\nsize_ratio = 1.2\n" + extra;
}

Scene Load(const std::string& text, const std::vector<std::string>& sets = {}) {
  return LoadSceneFromString(text, "tiny", sets).scene;
}

TEST(BedSetup, DefaultSceneIsValidAndHasThePapersZones) {
  BedSetup b = MakeBedSetup(DefaultScene());
  ASSERT_EQ(b.zones.size(), 5u);
  EXPECT_NEAR(b.chamber_radius, 0.35, 1e-12);
  EXPECT_NEAR(b.zones[0].r_outer, 0.07, 1e-12);
  // mean diameter of zone 1 = 35 d50
  EXPECT_NEAR(0.5 * (b.zones[0].d_min + b.zones[0].d_max), 35 * 0.21e-3, 1e-12);
  EXPECT_NEAR(b.zones[4].d_max / b.zones[4].d_min, 1.5, 1e-12);
  // the paper has 104,320 grains with its PSD; the uniform 1.5 size ratio gives the same order
  EXPECT_GT(b.total_particles(), 30000);
  EXPECT_LT(b.total_particles(), 300000);
}

TEST(BedSetup, KeyDependsOnBedInputsOnly) {
  BedSetup base = MakeBedSetup(Load(TinyScene()));
  // gravity, porosity, a zone factor and the settling friction change the bed
  for (const char* set : {"gravity.N=2", "soil.porosity=0.38", "dem.zone_scales=[20, 31]", "dem.settle_friction=0.05",
                          "dem.seed=2", "dem.rotation=free"})
    EXPECT_NE(MakeBedSetup(Load(TinyScene(), {set})).key, base.key) << set;
  // probe, IP, cycle, output and thread settings do not
  for (const char* set : {"cycle.peak_velocity=0.05", "ip.velocity=0.2", "probe.friction=0.5", "dem.threads=2",
                          "dem.checkpoint_every=100", "dem.vtk_every=500", "dem.porosity_tolerance=0.1",
                          "dem.settle_max_steps=5000", "rom.wedge_factor=20"})
    EXPECT_EQ(MakeBedSetup(Load(TinyScene(), {set})).key, base.key) << set;
  // gravity.N = 1 and gravity.g = 9.81 are the same gravity, hence the same bed
  EXPECT_EQ(MakeBedSetup(Load(TinyScene(), {"gravity.g=9.81"})).key, base.key);
}

TEST(BedSetup, RefusesStiffnessTooLowForTheGravity) {
  try {
    MakeBedSetup(Load(TinyScene(), {"gravity.N=15", "dem.stiffness_scale=1e-5"}));
    FAIL() << "no error";
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("dem.stiffness_scale = 1e-05"), std::string::npos) << m;
    EXPECT_NE(m.find("use dem.stiffness_scale >="), std::string::npos) << m;
  }
}

TEST(BedSetup, SceneCrossChecks) {
  auto msg = [](const std::vector<std::string>& sets) {
    try {
      Load(TinyScene(), sets);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg({"dem.zone_radii=[0.6, 0.5]"}).find("must be increasing"), std::string::npos);
  EXPECT_NE(msg({"dem.zone_radii=[0.5, 0.9]"}).find("last zone must end at the chamber wall"), std::string::npos);
  EXPECT_NE(msg({"dem.zone_scales=[20]"}).find("one scaling factor per zone"), std::string::npos);
  EXPECT_NE(msg({"dem.zone_radii=[0.5, 1.2]"}).find("element 2 of dem.zone_radii"), std::string::npos);
  EXPECT_NE(msg({"dem.settle_friction=0.5"}).find("must be <= soil.friction"), std::string::npos);
  EXPECT_NE(msg({"dem.zone_scales=[20, 90]"}).find("zone 2 is"), std::string::npos);
  EXPECT_NE(msg({"dem.zone_radii=\"x\""}).find("must be a non-empty list of numbers"), std::string::npos);
}

TEST(BedInsertion, ZonesGetTheirSizesWithoutOverlap) {
  BedSetup b = MakeBedSetup(Load(TinyScene()));
  DemModel m = PhaseModel(b, 1);
  std::vector<int> zone_of_id;
  DemState s = InsertZones(m, b.zones, b.chamber_radius, b.insertion_fraction, 3, &zone_of_id);
  ASSERT_EQ(s.size(), b.total_particles());
  std::vector<int> count(b.zones.size(), 0);
  for (int i = 0; i < s.size(); ++i) {
    const PrmZone& z = b.zones[zone_of_id[s.id[i]]];
    ++count[zone_of_id[s.id[i]]];
    double rho = std::hypot(s.x[i], s.y[i]);
    EXPECT_GE(2 * s.radius[i], z.d_min * (1 - 1e-12));
    EXPECT_LE(2 * s.radius[i], z.d_max * (1 + 1e-12));
    EXPECT_LE(rho + s.radius[i], z.r_outer * (1 + 1e-12));
    if (z.r_inner > 0) {
      EXPECT_GE(rho - s.radius[i], z.r_inner * (1 - 1e-12));
    }
    EXPECT_GE(s.z[i] - s.radius[i], 0.0);
    for (int j = 0; j < i; ++j) {
      double d = std::sqrt(std::pow(s.x[i] - s.x[j], 2) + std::pow(s.y[i] - s.y[j], 2) + std::pow(s.z[i] - s.z[j], 2));
      ASSERT_GE(d, s.radius[i] + s.radius[j]);
    }
  }
  for (size_t k = 0; k < b.zones.size(); ++k) EXPECT_EQ(count[k], b.zones[k].count);
  // the central zone has the finer grains
  EXPECT_LT(b.zones[0].d_max, b.zones[1].d_min);
}

// simple cubic lattice at spacing 2r (1 - eps) in a cylinder: porosity 1 - pi / (6 (1 - eps)^3) (the
// lens overlaps are 1e-6 of the volume) and 6 contacts per interior grain
TEST(BedMeasure, PorosityAndCoordinationOfACubicLattice) {
  DemSpec spec;
  spec.r_min = spec.r_max = 1e-3;
  spec.gravity[2] = 0.0;
  spec.rotation_free = false;
  const double Rc = 24e-3, eps = 1e-3, a = 2e-3 * (1 - eps);
  spec.planes.push_back(PlaneWall{{0, 0, 0}, {0, 0, 1}});
  spec.cylinders.push_back(CylinderWall{0, 0, Rc});
  DemModel m = BuildDemModel(spec);
  DemState s;
  for (int k = 0; k < 12; ++k)
    for (int j = -12; j <= 12; ++j)
      for (int i = -12; i <= 12; ++i) {
        double x = i * a, y = j * a, z = 1e-3 + k * a;
        if (std::hypot(x, y) <= Rc - 1e-3) AddParticle(m, s, x, y, z, 1e-3);
      }
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 0;
  DemAdvance(m, s, ws, o);  // builds the contact list
  MeasureOptions mo;
  mo.wall_margin = 4e-3;
  mo.bottom_margin = 3e-3;
  mo.top_margin = 3e-3;
  BedMeasurement r = MeasureBed(m, s, Rc, {}, mo);
  const double expect = 1.0 - M_PI / (6.0 * std::pow(1 - eps, 3));
  std::printf("lattice: porosity %.5f (expected %.5f; section %.4f, h %.4g, top %.4g), Z core %.4f, Z all %.4f\n", r.porosity, expect, r.porosity_section, r.surface_height, r.top_height,
              r.coordination_core, r.coordination);
  // the core cylinder (radius 20 mm = 10 lattice spacings) cuts the lattice's columns, which biases
  // the sampled fraction by O(1e-3) (measured 0.8e-3 ... 7e-3 for a 4-spacing radius); 3e-3
  EXPECT_NEAR(r.porosity, expect, 3e-3);
  EXPECT_DOUBLE_EQ(r.coordination_core, 6.0);
  EXPECT_LT(r.coordination, 6.0);  // boundary grains have fewer
  EXPECT_EQ(r.rattler_fraction, 0.0);
}

// runs a preparation to the end and returns the final bed
Bed Settle(const BedSetup& b, const BedControl& ctl = {}) {
  Bed bed;
  DemWorkspace ws;
  BedRun run = PrepareBed(b, bed, ws, ctl);
  EXPECT_EQ(run.status, BedStatus::kSettled) << run.message;
  return bed;
}

// stopped after a checkpoint and continued from the decoded bytes: the same final state bit for bit
TEST(BedPrepare, CheckpointResumeIsBitIdentical) {
  BedSetup b = MakeBedSetup(Load(TinyScene()));
  Bed full = Settle(b);
  ASSERT_TRUE(full.settled[0] && full.settled[1]);
  const std::int64_t total = full.steps[0] + full.steps[1];
  // stop once in phase 1 and once in phase 2
  for (std::int64_t stop_at : {full.steps[0] / 2, full.steps[0] + full.steps[1] / 2}) {
    std::string bytes;
    BedControl ctl;
    ctl.checkpoint = [&](const Bed& bd) { bytes = EncodeBed(bd, BedFileKind::kCheckpoint, b.key, b.inputs); };
    Bed first;
    ctl.stop = [&] { return first.steps[0] + first.steps[1] >= stop_at; };
    DemWorkspace ws;
    BedRun run = PrepareBed(b, first, ws, ctl);
    ASSERT_EQ(run.status, BedStatus::kInterrupted);
    ASSERT_FALSE(bytes.empty());
    Bed resumed;
    std::string why;
    ASSERT_TRUE(DecodeBed(bytes, BedFileKind::kCheckpoint, b.key, b.inputs, &resumed, &why)) << why;
    DemWorkspace ws2;  // a fresh process: nothing carried but the file
    BedRun run2 = PrepareBed(b, resumed, ws2, {});
    ASSERT_EQ(run2.status, BedStatus::kSettled) << run2.message;
    EXPECT_EQ(resumed.steps[0] + resumed.steps[1], total);
    EXPECT_EQ(StateHash(resumed.state), StateHash(full.state)) << "stopped at " << stop_at;
    EXPECT_EQ(resumed.state.id, full.state.id);
  }
}

// Frictionless grains and walls: in static equilibrium the contacts crossing a level carry the
// weight above it, so sigma_v(plane) equals |g| m_above / A, and with a uniform density this is
// rho_b g (h - z). Bands: plane vs weight above 3% at every slab in [0.25 h, 0.75 h] (residual
// motion; static forces without dashpots; measured 0.993-0.999); plane vs rho_b g (h - z) 10% in
// the same slabs, rho_b and h from the cross-section porosity (measured 0.994-1.075: the top layers
// are looser than the rest, h is defined from the mass, and the bed is only ~8 grains high; near
// the rough top the ratio reaches 1.3-1.5, which is why the top is left out).
// Frictionless beds keep creeping at E_kin / (M g d) ~ 2e-6 (measured: 2e6 steps did not reach
// 1e-6), so this test stops at 1e-5. 15 g used to stop on excessive overlap while the cloud rained
// onto the floor (impacts at ~3 m/s); with the deposition speed cap it settles like 1 g.
TEST(BedPrepare, FrictionlessColumnIsHydrostaticAt1gAnd15g) {
  for (const char* N : {"1", "15"}) {
    BedSetup b = MakeBedSetup(
        Load(TinyScene(), {"dem.chamber_scale=0.06", "dem.stiffness_scale=1.5e-3", std::string("gravity.N=") + N}));
    b.friction = 0.0;  // soil.friction must be > 0 in a scene; the test wants frictionless grains
    b.settle_friction = 0.0;
    b.ke_ratio_stop = 1e-5;
    Bed bed = Settle(b);
    BedMeasurement r = MeasureSettledBed(b, bed.state);
    std::printf("N = %s: %d grains, %lld + %lld steps (%.2f + %.2f s), n = %.4f, Z = %.2f, K0 = %.3f, "
                "sigma ratio %.3f-%.3f, max overlap %.4f (while settling %.4f)\n",
                N, bed.state.size(), (long long)bed.steps[0], (long long)bed.steps[1], bed.wall_time[0],
                bed.wall_time[1], r.porosity, r.coordination, r.K0, r.stress_ratio_min, r.stress_ratio_max,
                r.max_overlap_ratio, bed.max_overlap_ratio);
    EXPECT_LT(bed.max_overlap_ratio, 0.03);
    for (const auto& lv : r.levels) {
      double f = lv.z / r.surface_height;
      std::printf("  z/h %.2f: plane/weight %.4f, plane/(rho_b g (h - z)) %.4f\n", f,
                  lv.sigma_v_plane / lv.sigma_v_weight, lv.sigma_v_plane / lv.rho_b_g_depth);
      if (f < 0.25 || f > 0.75) continue;
      EXPECT_NEAR(lv.sigma_v_plane / lv.sigma_v_weight, 1.0, 0.03) << N << " z " << lv.z;
      EXPECT_NEAR(lv.sigma_v_plane / lv.rho_b_g_depth, 1.0, 0.10) << N << " z " << lv.z;
    }
    EXPECT_GT(r.porosity, 0.3);
    EXPECT_LT(r.porosity, 0.5);
  }
}

}  // namespace
}  // namespace burrow::dem
