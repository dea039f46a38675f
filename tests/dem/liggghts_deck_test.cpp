// The LIGGGHTS deck writer (dem_reference/liggghts_deck.h): the data file holds every grain with
// its exact values, the physics block writes burrow's pair mixing, walls LIGGGHTS has no primitive
// for are refused, and a scene's deck has the zones, settling phases and meshes of burrow's set-up.
#include "dem_reference/liggghts_deck.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "common/cycle_rules.h"
#include "common/error.h"
#include "common/scene.h"

namespace {

using namespace burrow;
using namespace burrow::dem;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(LiggghtsDeck, DataFileHoldsEveryGrainExactly) {
  DemSpec spec;
  spec.r_min = 1e-3;
  spec.r_max = 2e-3;
  DemModel m = BuildDemModel(spec);
  DemState s;
  AddParticle(m, s, 0.1, -0.2, 0.3, 1.5e-3, 0.01, 0.02, -1.0 / 3.0);
  AddParticle(m, s, 0.0, 0.0, 0.01, 1e-3);
  LiggghtsBox box;
  box.lo[2] = -0.01;
  box.hi[0] = box.hi[1] = box.hi[2] = 1.0;
  const std::string d = LiggghtsDataFile(s, 2650.0, box, "test");
  EXPECT_NE(d.find("2 atoms\n3 atom types\n"), std::string::npos);
  EXPECT_NE(d.find("-0.01 1 zlo zhi"), std::string::npos);
  // id type diameter density x y z, numbers that read back to the same doubles
  std::istringstream atoms(d.substr(d.find("Atoms\n\n") + 7));
  int id, type;
  double dia, rho, x, y, z;
  atoms >> id >> type >> dia >> rho >> x >> y >> z;
  EXPECT_EQ(id, 1);
  EXPECT_EQ(type, 1);
  EXPECT_EQ(dia, 2.0 * s.radius[0]);
  EXPECT_EQ(rho, 2650.0);
  EXPECT_EQ(x, s.x[0]);
  EXPECT_EQ(y, s.y[0]);
  EXPECT_EQ(z, s.z[0]);
  std::istringstream vel(d.substr(d.find("Velocities\n\n") + 12));
  double vx, vy, vz;
  vel >> id >> vx >> vy >> vz;
  EXPECT_EQ(vz, s.vz[0]);  // -1/3 exactly
}

TEST(LiggghtsDeck, PhysicsBlockWritesBurrowsPairMixingAndWalls) {
  DemSpec spec;  // sand grains mu 0.275, steel walls mu 0.35, probe mu 0.35
  spec.grain.restitution = 0.4;
  spec.wall.restitution = 0.9;
  spec.planes.push_back(PlaneWall{{0, 0, 0.002}, {0, 0, 1}});
  spec.cylinders.push_back(CylinderWall{0.0, 0.0, 0.05});
  DemModel m = BuildDemModel(spec);
  const std::string p = LiggghtsPhysics(m, 0.1);
  // friction: grain-grain the given 0.1, grain-wall and grain-probe min(0.275, 0.35) = contact.h's
  EXPECT_NE(p.find("coefficientFriction peratomtypepair 3 0.1 0.275 0.275 0.275 0.35 0.35 0.275 0.35 0.35\n"),
            std::string::npos)
      << p;
  // restitution: sqrt(e_i e_j), the same constant MakeWallPair damps with
  const double e_gw = std::sqrt(0.4 * 0.9);
  EXPECT_NE(p.find("coefficientRestitution peratomtypepair 3 " + FormatValue(std::sqrt(0.4 * 0.4)) + " " +
                   FormatValue(e_gw) + " "),
            std::string::npos)
      << p;
  EXPECT_NE(p.find("youngsModulus peratomtype " + FormatValue(m.spec.grain.youngs_modulus)), std::string::npos);
  EXPECT_NE(p.find("timestep " + FormatValue(m.dt) + "\n"), std::string::npos);
  EXPECT_NE(p.find("neighbor " + FormatValue(m.skin) + " bin"), std::string::npos);
  EXPECT_NE(p.find("primitive type 2 zplane 0.002 limitForce on"), std::string::npos);
  EXPECT_NE(p.find("primitive type 2 zcylinder 0.05 0 0 limitForce on"), std::string::npos);
  EXPECT_NE(p.find("fix gravity all gravity 9.81 vector 0 0 -1"), std::string::npos);
  EXPECT_EQ(LiggghtsIntegrator(m, 0.0), "fix integrate all nve/sphere\n");  // free rotation
  spec.rotation_free = false;
  DemModel r = BuildDemModel(spec);
  EXPECT_EQ(LiggghtsIntegrator(r, 0.0), "fix integrate all nve\n");
  EXPECT_EQ(LiggghtsIntegrator(r, 0.5), "fix integrate all nve/limit absolute " + FormatValue(0.5 * r.dt) + "\n");
  // a tilted plane has no LIGGGHTS primitive
  spec.planes.push_back(PlaneWall{{0, 0, 0}, {0, 0.6, 0.8}});
  EXPECT_THROW(LiggghtsPhysics(BuildDemModel(spec), 0.1), InputError);
}

TEST(LiggghtsDeck, SceneDeckHasTheZonesPhasesMeshesAndTheIpSteps) {
  LoadedScene L = LoadSceneFromString("[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\n"
                                      "stiffness_scale = 1e-3\nsize_ratio = 1.2\ninsertion_fraction = 0.3\n"
                                      "[probe]\ncone_diameter = 0.006\nshaft_diameter = 0.0065\nshaft_length = 0.005\n"
                                      "neck_length = 0.001\ntip_length = 0.005\n[ip]\ndepth = 0.018\nvelocity = 0.4\n",
                                      "test");
  const BedSetup setup = MakeBedSetup(L.scene);
  LiggghtsExportOptions o;
  const LiggghtsDeck deck = MakeLiggghtsDeck(L.scene, setup, o);
  ASSERT_EQ(deck.files.front().path, "in.burrow");
  const std::string& d = deck.files.front().text;
  EXPECT_EQ(deck.particles, setup.total_particles());
  EXPECT_EQ(Count(d, "insert/pack"), 2);
  for (const auto& z : setup.zones) EXPECT_NE(d.find("particles_in_region " + std::to_string(z.count)), std::string::npos);
  EXPECT_EQ(Count(d, "particletemplate/sphere"), 10);  // five sizes per zone
  EXPECT_NE(d.find("# phase 1: the reduced grain friction dem.settle_friction = 0.1"), std::string::npos);
  EXPECT_NE(d.find("unfix m_friction\nfix m_friction all property/global coefficientFriction peratomtypepair 3 0.275"),
            std::string::npos);
  EXPECT_EQ(deck.parts, (std::vector<std::string>{"shaft", "neck", "tip", "cone"}));
  EXPECT_EQ(deck.files.size(), 1u + 4u);  // the deck and four meshes, no data file
  // ceil((1 mm + ip.depth) / v / dt) steps, about 400 output windows
  EXPECT_EQ(deck.ip_steps, std::int64_t(std::ceil((1e-3 + 0.018) / 0.4 / deck.dt)));
  EXPECT_EQ(deck.output_every, int(deck.ip_steps / 400));
  // the box holds the cloud and the probe above it
  EXPECT_GE(deck.box.hi[2], deck.cloud_height + 1e-3 + deck.probe_length);
  EXPECT_DOUBLE_EQ(deck.probe_length, 0.003 / std::tan(M_PI / 6.0) + 0.005 + 0.001 + 0.005);
  // the bed-only deck stops after settling and keeps the bed
  o.stage = "bed";
  const LiggghtsDeck bed = MakeLiggghtsDeck(L.scene, setup, o);
  EXPECT_NE(bed.files.front().text.find("write_data bed_settled.data"), std::string::npos);
  EXPECT_EQ(bed.files.front().text.find("mesh/surface"), std::string::npos);
  EXPECT_EQ(bed.ip_steps, 0);
  o.stage = "se";
  EXPECT_THROW(MakeLiggghtsDeck(L.scene, setup, o), InputError);
}

TEST(LiggghtsDeck, StifferGrainsWhileTheProbeMovesAsBurrowsIp) {
  const std::string text = "[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\n"
                           "stiffness_scale = 1e-3\nprobe_stiffness_scale = 4e-3\nmax_overlap = 0.1\nsize_ratio = 1.2\n"
                           "[probe]\ncone_diameter = 0.006\nshaft_diameter = 0.0065\nshaft_length = 0.005\n"
                           "neck_length = 0.001\ntip_length = 0.005\n[ip]\ndepth = 0.018\n";
  LoadedScene L = LoadSceneFromString(text, "test");
  const BedSetup setup = MakeBedSetup(L.scene);
  const DemModel ip = IpModel(L.scene, setup), bed = PhaseModel(setup, 2);
  EXPECT_DOUBLE_EQ(ip.spec.grain.youngs_modulus, 4.0 * bed.spec.grain.youngs_modulus);
  EXPECT_DOUBLE_EQ(ip.spec.probe.youngs_modulus, ip.spec.wall.youngs_modulus);
  EXPECT_DOUBLE_EQ(ip.spec.probe.friction, 0.35);
  EXPECT_DOUBLE_EQ(ip.spec.max_overlap_ratio, 0.1);
  EXPECT_NEAR(ip.dt, 0.5 * bed.dt, 1e-12 * bed.dt);  // dt ~ G^-1/2
  // the deck that settles its own bed switches to the stiffer grains and their time step for the IP
  const LiggghtsDeck deck = MakeLiggghtsDeck(L.scene, setup, LiggghtsExportOptions{});
  const std::string& d = deck.files.front().text;
  EXPECT_EQ(deck.dt, ip.dt);
  EXPECT_NE(d.find("timestep " + FormatValue(bed.dt) + "\n"), std::string::npos);
  const size_t swap = d.find("unfix m_youngs\nfix m_youngs all property/global youngsModulus peratomtype " +
                             FormatValue(ip.spec.grain.youngs_modulus));
  ASSERT_NE(swap, std::string::npos) << d;
  EXPECT_NE(d.find("timestep " + FormatValue(ip.dt) + "\n", swap), std::string::npos);
  EXPECT_LT(swap, d.find("mesh/surface/stress"));
  EXPECT_EQ(deck.ip_steps, std::int64_t(std::ceil((1e-3 + 0.018) / 0.4 / ip.dt)));
}

const char* kCycleScene =
    "[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\nstiffness_scale = 1e-3\n"
    "size_ratio = 1.2\nload_filter_time = 0.0005\npeak_expansion = 0.1\n"
    "[probe]\ncone_diameter = 0.006\nshaft_diameter = 0.0065\nshaft_length = 0.005\nneck_length = 0.001\n"
    "tip_length = 0.005\nfriction = 0.3\n[soil]\nfriction = 0.27\n[ip]\ndepth = 0.018\n"
    "[cycle]\nincrements = 3\ntarget_fraction = 0.7\nadvance_max = 0.25\nsettle_velocity = 0.004\n"
    "oscillation_velocity = 0.05\noscillation_left = 0.002\noscillation_right = 0.004\noscillation_back = 0.002\n";

// LIGGGHTS 3.8's variable rule: no variable named by a fix or defined before the fixes' variables is
// redefined before the last fix that names a variable (the $(...) of a fix line are evaluated once)
void ExpectVariableOrder(const std::string& d) {
  std::istringstream in(d);
  std::string line;
  std::map<std::string, int> defined;  // name -> line of its first definition
  std::set<std::string> named;         // variables named by fixes
  int n = 0, first_redefinition = -1;
  std::vector<std::pair<int, std::string>> fix_refs;
  const std::regex ref("v_([A-Za-z0-9_]+)");
  while (std::getline(in, line)) {
    ++n;
    std::istringstream w(line);
    std::string cmd, name;
    w >> cmd >> name;
    if (cmd == "variable") {
      if (defined.count(name) && first_redefinition < 0) first_redefinition = n;
      defined.emplace(name, n);
    } else if (cmd == "fix") {
      const std::string named_once = std::regex_replace(line, std::regex("\\$\\([^)]*\\)"), "");
      for (std::sregex_iterator it(named_once.begin(), named_once.end(), ref), end; it != end; ++it)
        fix_refs.push_back({n, (*it)[1]});
    }
  }
  ASSERT_GT(first_redefinition, 0);
  ASSERT_FALSE(fix_refs.empty());
  for (const auto& [at, name] : fix_refs) {
    if (name == "out_every") continue;  // an index variable: never redefined
    ASSERT_TRUE(defined.count(name)) << name << " (line " << at << ") is never defined";
    EXPECT_LT(defined[name], first_redefinition) << name << " is defined after the first redefinition";
  }
  // defined-before-the-first-redefinition variables are never redefined
  std::istringstream again(d);
  std::set<std::string> early;
  for (const auto& [name, at] : defined)
    if (at < first_redefinition) early.insert(name);
  std::map<std::string, int> times;
  n = 0;
  while (std::getline(again, line)) {
    std::istringstream w(line);
    std::string cmd, name;
    w >> cmd >> name;
    if (cmd == "variable" && ++times[name] > 1 && early.count(name)) {
      // the state variables are defined (with 0) before the first redefinition too: a fix must not name them
      for (const auto& [at, ref_name] : fix_refs) EXPECT_NE(ref_name, name) << "a fix names redefined " << name;
    }
  }
}

// The cycle deck: the staves, the stage machine's six stages with their criteria, the numbers of
// cycle_rules.h for this scene, and LIGGGHTS 3.8's variable rule (every variable a fix names is
// defined before the first variable the deck redefines).
TEST(LiggghtsCycleDeck, StagesCriteriaRulesAndVariableOrder) {
  LoadedScene L = LoadSceneFromString(kCycleScene, "test");
  const BedSetup setup = MakeBedSetup(L.scene);
  LiggghtsExportOptions o;
  o.stage = "cycle";
  o.staves = 6;
  const LiggghtsDeck deck = MakeLiggghtsDeck(L.scene, setup, o);
  const std::string& d = deck.files.front().text;
  const CycleSpec& cy = L.scene.cycle;
  EXPECT_EQ(deck.parts, (std::vector<std::string>{"shaft", "neck", "tip", "cone"}));
  EXPECT_EQ(deck.meshes.size(), 2u * 6u + 2u);
  // the deck, the staves, neck and cone, and the IP's solid shaft and tip anchor
  EXPECT_EQ(deck.files.size(), 1u + deck.meshes.size() + 2u);
  EXPECT_EQ(Count(d, " mesh/surface/stress file meshes/"), 4 + 12);
  EXPECT_EQ(Count(d, " linear/variable "), 4 + 12);
  EXPECT_NE(d.find("n_meshes 14 meshes shaft_1 shaft_2"), std::string::npos);
  // the chunk: dem.load_filter_time in whole samples of 10 steps
  EXPECT_EQ(deck.cycle_chunk % 10, 0);
  EXPECT_NEAR(deck.cycle_chunk * deck.dt, 0.0005, 5.0 * deck.dt);
  EXPECT_EQ(deck.output_every % 5, 0);
  // every stage starts, ends on its criteria, and is reported
  for (const char* st : {"SE", "TPO", "TAE", "SC", "SR", "TAC"}) {
    EXPECT_NE(d.find(std::string("print \"burrow: stage ") + st + " starts"), std::string::npos) << st;
    EXPECT_NE(d.find(std::string("print \"burrow: stage ") + st + " end ${end}"), std::string::npos) << st;
    EXPECT_NE(d.find(std::string("label ") + st + "_loop\n"), std::string::npos) << st;
  }
  for (const char* e : {"C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8", "C10", "anchor_slip", "timeout"})
    EXPECT_NE(d.find(std::string("variable end string ") + e + "\""), std::string::npos) << e;
  EXPECT_NE(d.find("print \"burrow: cycle done"), std::string::npos);
  // the numbers of cycle_rules.h for this scene
  const ProbeDimensions dims = DimensionsOf(L.scene.probe);
  EXPECT_DOUBLE_EQ(deck.advance_limit, AdvanceLimit(cy, 2.0 * dims.cone_radius));
  EXPECT_NE(d.find("$(v_adv_T>=" + FormatValue(AdvanceLimit(cy, 2.0 * dims.cone_radius)) + "*(1-1e-9))"),
            std::string::npos);
  EXPECT_NE(d.find("variable F_S_target equal $(" + FormatValue(cy.target_fraction) + "*v_Fpk)"), std::string::npos);
  // F_S,r,peak as PeakCurve::peak: the largest mean over dem.peak_steady_window of ER_S, the
  // chunks that span it at the peak test's constant velocity
  // (defined with the chunk means: a fix defined later gets no samples in runs without set-up)
  const double T = deck.cycle_chunk * deck.dt, R_S = dims.shaft_radius;
  const long K = std::min(std::lround(L.scene.dem.peak_steady_window * R_S / (cy.peak_velocity * T)),
                          long(std::ceil(L.scene.dem.peak_expansion * R_S / (cy.peak_velocity * T))));
  EXPECT_GT(K, 1);
  const std::string K_text = std::to_string(K);
  const size_t pkwin = d.find("fix pkwin all ave/time 10 " + std::to_string(deck.cycle_chunk / 10) + " " +
                              std::to_string(deck.cycle_chunk) + " v_F_S ave window " + K_text + "\n");
  ASSERT_NE(pkwin, std::string::npos);
  EXPECT_GT(pkwin, d.find("fix cyc all ave/time"));
  EXPECT_LT(pkwin, d.find("run $(ceil(step/"));  // before the run with set-up that aligns the chunks
  EXPECT_NE(d.find("variable Fpk equal $((v_pkn<" + K_text + ")*(0)+(1-(v_pkn<" + K_text + "))*((v_pkn==" + K_text +
                   "||f_pkwin>v_Fpk)*(f_pkwin)+"),
            std::string::npos);
  EXPECT_LT(d.find("label PK_back\nunfix pkwin"), d.find("variable F_S_target equal"));
  // TipAnchorTarget: (Q_S,max + Q_T at the end of TPO) / soil.friction
  EXPECT_NE(d.find("variable F_T_target equal $((v_QSmax+v_QT_end)/" + FormatValue(0.27) + ")"), std::string::npos);
  // C3, mu_p, on Q_T's mean over each completed period of the oscillation (PeriodMean)
  EXPECT_NE(d.find("$(v_qdone==1&&" + FormatValue(0.3) + "*v_mF_S-v_qmean<0)"), std::string::npos);
  EXPECT_NE(d.find("variable qdone equal $(v_qtime>=" + FormatValue(OscillationPeriod(cy)) + "-0.5*"), std::string::npos);
  EXPECT_NE(d.find("Q_T ${QT_end} Q_S"), std::string::npos);  // TPO's record: the Q_T C3 tests
  EXPECT_NE(d.find("$(" + FormatValue(0.27) + "*v_mF_T-v_mQ_S<0)"), std::string::npos);  // C9, mu
  // IncrementSettling on the chunk velocity; the increments of ForceIncrements
  EXPECT_NE(d.find("$(v_nsamp>=" + std::to_string(IncrementSettling::kMinSteps) + "&&v_vch<" +
                   FormatValue(cy.settle_velocity) + "&&v_vch<v_vpk&&(v_vpk>=" + FormatValue(cy.settle_velocity) +
                   "||v_vch<0.5*v_vpk))"),
            std::string::npos);
  EXPECT_NE(d.find("variable inc_step equal $((v_F_S_target-v_mF_S)/3)"), std::string::npos);
  EXPECT_NE(d.find("variable Fapp_S equal $(v_F_S_target-(3-v_inc)*v_inc_step)"), std::string::npos);
  EXPECT_NE(d.find("$(v_u_S/" + FormatValue(dims.shaft_radius) + ">" + FormatValue(cy.ER_S_max) + ")"), std::string::npos);
  EXPECT_NE(d.find("$(v_u_T/" + FormatValue(dims.cone_radius) + ">" + FormatValue(cy.ER_T_max) + ")"), std::string::npos);
  // the peak test stops at dem.peak_expansion
  EXPECT_NE(d.find("$(v_u_S>=" + FormatValue(0.1 * dims.shaft_radius) + "*(1-1e-9))"), std::string::npos);

  ExpectVariableOrder(d);
}

TEST(LiggghtsCycleDeck, CyclesTheDeckCannotRunAreRefused) {
  LoadedScene L = LoadSceneFromString(kCycleScene, "test");
  const BedSetup setup = MakeBedSetup(L.scene);
  LiggghtsExportOptions o;
  o.stage = "cycle";
  auto refused = [&](Scene sc, int staves, const std::string& what) {
    o.staves = staves;
    try {
      MakeLiggghtsDeck(sc, setup, o);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  Scene sc = L.scene;
  sc.ip.install = "drilled";
  refused(sc, 8, "ip.install = drilled: the LIGGGHTS cycle deck installs the probe by the initial penetration or "
                 "wishes it in place (allowed: ip, wished_in_place)");
  sc = L.scene;
  sc.cycle.cycles = 2;
  refused(sc, 8, "cycle.cycles = 2");
  refused(L.scene, 3, "--staves = 3: must be in [4, 64]");
}

// The cycle deck with the probe wished in place and the cone tilting (the DEM reference's scene): no
// IP and no forces.txt; the cone point placed ip.depth below the surface; the grains overlapping each
// part (and the ball) deleted and the bed settled on burrow's test; the cone's mesh joined to its
// ball and turned about its base by rotate/variable superposed on its linear move.
TEST(LiggghtsCycleDeck, WishedInPlaceWithTheTiltingCone) {
  LoadedScene L = LoadSceneFromString(kCycleScene, "test");
  Scene sc = L.scene;
  sc.ip.install = "wished_in_place";
  sc.probe.cone_motion = "tilt";
  const BedSetup setup = MakeBedSetup(sc);
  LiggghtsExportOptions o;
  o.stage = "cycle";
  o.staves = 6;
  const LiggghtsDeck deck = MakeLiggghtsDeck(sc, setup, o);
  const std::string& d = deck.files.front().text;
  EXPECT_TRUE(deck.wished_in_place);
  EXPECT_EQ(deck.ip_steps, 0);
  EXPECT_EQ(deck.wip_settle_max_steps, sc.dem.settle_max_steps);
  EXPECT_EQ(d.find("forces.txt"), std::string::npos);
  EXPECT_EQ(d.find("variable ip_steps index"), std::string::npos);
  EXPECT_EQ(d.find("ip starts"), std::string::npos);
  EXPECT_NE(d.find("variable z_start equal ${surface}-" + FormatValue(sc.ip.depth) + "\n"), std::string::npos);
  for (const char* part : {"shaft", "tip", "neck", "cone", "ball"})
    EXPECT_NE(d.find(std::string("variable wip_") + part + " atom"), std::string::npos) << part;
  EXPECT_NE(d.find("group wip_gone variable wip_gone\ndelete_atoms group wip_gone compress yes\n"), std::string::npos);
  EXPECT_NE(d.find("${wip_ke_ratio} < " + FormatValue(sc.dem.settle_ke_ratio) + "\""), std::string::npos);
  EXPECT_NE(d.find("$(step-v_wip_step0) >= " + std::to_string(sc.dem.settle_max_steps) + "\""), std::string::npos);
  // the cycle follows the settling
  EXPECT_LT(d.find("print \"burrow: wished in place settled"), d.find("label PK_loop"));
  // the tilt: no lateral translation; the turn after the linear move, about the base's centre
  const ProbeDimensions dims = DimensionsOf(sc.probe);
  const double h = ConeHeight(dims);
  EXPECT_NE(d.find("variable vx_cone equal 0\n"), std::string::npos);
  const size_t move = d.find("fix move_cone all move/mesh mesh cone linear/variable v_vx_cone v_zero v_vz_T\n");
  const size_t turn = d.find("fix tilt_cone all move/mesh mesh cone rotate/variable origin 0 0 $(v_z_start+" +
                             FormatValue(h) + ") axis 0 -1 0 omega v_om_cone\n");
  ASSERT_NE(move, std::string::npos);
  ASSERT_NE(turn, std::string::npos);
  EXPECT_LT(move, turn);
  EXPECT_NE(d.find("variable om_cone equal v_vx_point/(" + FormatValue(h) + "*sqrt(1-(v_x_point/" + FormatValue(h) +
                   ")^2))"),
            std::string::npos);
  EXPECT_NE(d.find("print \"burrow: cone point offset at the end of TPO $(v_x_point) m\""), std::string::npos);
  EXPECT_NE(d.find("dump cone_end all mesh/stl 1 cone_end*.stl cone"), std::string::npos);
  // the cone's mesh reaches the ball's top, R_c above the base
  double z_top = -1.0;
  for (const auto& f : deck.files)
    if (f.path == "meshes/cone.stl") {
      std::istringstream in(f.text);
      for (std::string w; in >> w;)
        if (w == "vertex") {
          double x, y, z;
          in >> x >> y >> z;
          z_top = std::max(z_top, z);
        }
    }
  EXPECT_NEAR(z_top, h + dims.cone_radius, 1e-9);
  ExpectVariableOrder(d);
}

}  // namespace
