#include "common/params.h"

#include <numbers>

#include "common/error.h"
#include "common/text.h"

namespace burrow {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180.0;

// accessor helpers: captureless lambdas decay to the function pointers the table stores
#define REAL(path) +[](Scene& s) -> double* { return &s.path; }
#define INT(path) +[](Scene& s) -> int* { return &s.path; }
#define TEXT(path) +[](Scene& s) -> std::string* { return &s.path; }
#define LIST(path) +[](Scene& s) -> std::vector<double>* { return &s.path; }

ParamDef Real(std::string key, std::string unit, double to_si, double def, double lo, bool lo_open,
              double hi, bool hi_open, std::string doc, double* (*acc)(Scene&)) {
  ParamDef p{};
  p.key = std::move(key);
  p.kind = ParamKind::Real;
  p.unit = std::move(unit);
  p.to_si = to_si;
  p.default_value = def;
  p.lower = lo;
  p.upper = hi;
  p.lower_open = lo_open;
  p.upper_open = hi_open;
  p.doc = std::move(doc);
  p.real = acc;
  return p;
}
// (0, hi] in scene units: the common "positive and bounded" dimension
ParamDef Positive(std::string key, std::string unit, double def, double hi, std::string doc,
                  double* (*acc)(Scene&)) {
  return Real(std::move(key), std::move(unit), 1.0, def, 0.0, true, hi, false, std::move(doc), acc);
}
ParamDef Angle(std::string key, double def, double lo, double hi, std::string doc,
               double* (*acc)(Scene&)) {
  return Real(std::move(key), "deg", kDeg, def, lo, false, hi, false, std::move(doc), acc);
}
ParamDef Integer(std::string key, double def, double lo, double hi, std::string doc, int* (*acc)(Scene&)) {
  ParamDef p{};
  p.key = std::move(key);
  p.kind = ParamKind::Integer;
  p.unit = "-";
  p.to_si = 1.0;
  p.default_value = def;
  p.lower = lo;
  p.upper = hi;
  p.doc = std::move(doc);
  p.integer = acc;
  return p;
}
ParamDef Text(std::string key, std::string doc, std::string* (*acc)(Scene&)) {
  ParamDef p{};
  p.key = std::move(key);
  p.kind = ParamKind::Text;
  p.unit = "-";
  p.to_si = 1.0;
  p.default_value = kNone;
  p.doc = std::move(doc);
  p.text = acc;
  return p;
}
ParamDef Choice(std::string key, std::vector<std::string> choices, std::string def, std::string doc,
                std::string* (*acc)(Scene&)) {
  ParamDef p = Text(std::move(key), std::move(doc), acc);
  p.kind = ParamKind::Choice;
  p.choices = std::move(choices);
  p.default_text = std::move(def);
  return p;
}
// a TOML array of numbers, each in the range; default in TOML syntax
ParamDef RealList(std::string key, std::string unit, std::string def, double lo, bool lo_open, double hi,
                  bool hi_open, std::string doc, std::vector<double>* (*acc)(Scene&)) {
  ParamDef p{};
  p.key = std::move(key);
  p.kind = ParamKind::RealList;
  p.unit = std::move(unit);
  p.to_si = 1.0;
  p.default_value = kNone;
  p.default_text = std::move(def);
  p.lower = lo;
  p.upper = hi;
  p.lower_open = lo_open;
  p.upper_open = hi_open;
  p.doc = std::move(doc);
  p.list = acc;
  return p;
}
ParamDef WithUnit(ParamDef p, std::string unit) {
  p.unit = std::move(unit);
  return p;
}
ParamDef InGroup(ParamDef p, std::string group) {
  p.group = std::move(group);
  return p;
}

std::vector<ParamDef> BuildTable() {
  std::vector<std::string> bodies;
  for (const auto& [name, g] : KnownBodies()) bodies.push_back(name);
  const ParamDef title = Text("title", "free-text description of the scene", TEXT(title));

  return {
      title,
      // gravity: exactly one of N, g, body (default N = 1); resolved into Scene::gravity
      InGroup(Real("gravity.N", "-", 1.0, 1.0, kMinN, false, kMaxN, false,
                   "gravity as a multiple N of 9.81 m/s2 (Table 2)", nullptr), "gravity"),
      InGroup(Real("gravity.g", "m/s2", 1.0, kNone, kMinN * kEarthGravity, false, kMaxN * kEarthGravity,
                   false, "gravitational acceleration g", nullptr), "gravity"),
      InGroup(Choice("gravity.body", bodies, "", "named body: surface gravity from the body table", nullptr),
              "gravity"),

      Positive("chamber.diameter", "m", 0.7, 100.0, "chamber diameter D_C", REAL(chamber.diameter)),
      Positive("chamber.height", "m", 0.7, 100.0, "chamber height H_C", REAL(chamber.height)),

      Real("soil.particle_density", "kg/m3", 1.0, 2650.0, 500.0, false, 10000.0, false,
           "grain density rho_s", REAL(soil.particle_density)),
      // density: porosity or void ratio (default porosity 0.40)
      InGroup(Real("soil.porosity", "-", 1.0, 0.40, 0.2, false, 0.8, false, "porosity n",
                   REAL(soil.porosity)), "density"),
      InGroup(Real("soil.void_ratio", "-", 1.0, kNone, 0.25, false, 4.0, false,
                   "void ratio e = n / (1 - n), instead of porosity", nullptr), "density"),
      Real("soil.relative_density", "-", 1.0, 0.86, 0.0, false, 1.0, false, "relative density D_r",
           REAL(soil.relative_density)),
      Positive("soil.d50", "m", 0.21e-3, 0.1, "median grain size D_50", REAL(soil.d50)),
      Choice("soil.strength", {"constant", "bolton"}, "constant",
             "friction and dilation: constant phi, psi, or stress dependent after Bolton (1986)",
             TEXT(soil.strength)),
      Angle("soil.phi", 40.0, 15.0, 50.0, "peak friction angle phi (constant model)", REAL(soil.phi)),
      Angle("soil.psi", 10.0, 0.0, 40.0, "dilation angle psi (constant model), psi <= phi", REAL(soil.psi)),
      Angle("soil.phi_cv", 32.0, 15.0, 45.0, "critical-state friction angle phi_cv (Bolton, Jaky K0)",
            REAL(soil.phi_cv)),
      Real("soil.bolton_Q", "-", 1.0, 10.0, 0.0, false, 100.0, false,
           "Bolton (1986) Q in I_R = D_r (Q - ln p'[kPa]) - R (10 for quartz sands: ln of the crushing stress in kPa; "
           "a DEM material's element tests give their own)", REAL(soil.bolton_Q)),
      Real("soil.bolton_R", "-", 1.0, 1.0, -2.0, false, 5.0, false, "Bolton (1986) R", REAL(soil.bolton_R)),
      Choice("soil.K0_model", {"jaky", "given"}, "jaky", "K0 = 1 - sin(phi_cv) (Jaky) or soil.K0",
             TEXT(soil.K0_model)),
      Real("soil.K0", "-", 1.0, 0.45, 0.1, false, 3.0, false, "earth pressure coefficient at rest K0 (given)",
           REAL(soil.K0)),
      Positive("soil.G_ref", "Pa", 60e6, 1e11, "small-strain shear modulus G at p_ref", REAL(soil.G_ref)),
      Positive("soil.p_ref", "Pa", 100e3, 1e8, "reference mean stress p_ref of G(p)", REAL(soil.p_ref)),
      Real("soil.n_G", "-", 1.0, 1.0 / 3.0, 0.0, false, 1.0, false,
           "exponent n_G of G(p) = G_ref (p/p_ref)^n_G (1/3 Hertzian DEM, ~0.5 sand)", REAL(soil.n_G)),
      Real("soil.poisson", "-", 1.0, 0.2, 0.0, false, 0.5, true, "Poisson's ratio nu of the soil skeleton",
           REAL(soil.poisson)),
      Real("soil.friction", "-", 1.0, 0.275, 0.0, true, 2.0, false,
           "soil friction coefficient mu (tip anchor target (Q_S + Q_T) / mu)", REAL(soil.friction)),

      Positive("probe.shaft_diameter", "m", 0.0374, 10.0, "original shaft diameter D_S",
               REAL(probe.shaft_diameter)),
      Positive("probe.cone_diameter", "m", 0.0356, 10.0, "neck, tip and cone diameter d_c",
               REAL(probe.cone_diameter)),
      Positive("probe.shaft_length", "m", 0.178, 10.0, "shaft (shaft anchor) length h_S = 5 d_c",
               REAL(probe.shaft_length)),
      Positive("probe.neck_length", "m", 0.0356, 10.0, "neck length h_N = d_c", REAL(probe.neck_length)),
      Positive("probe.tip_length", "m", 0.0356, 10.0, "tip cylinder (tip anchor) length h_TCyl = d_c",
               REAL(probe.tip_length)),
      Real("probe.cone_angle", "deg", kDeg, 60.0, 10.0, false, 170.0, false, "cone apex angle",
           REAL(probe.cone_angle)),
      Positive("probe.density", "kg/m3", 8050.0, 30000.0, "probe material density rho_p", REAL(probe.density)),
      Real("probe.friction", "-", 1.0, 0.35, 0.0, false, 2.0, false, "probe-soil friction mu_p",
           REAL(probe.friction)),
      Choice("probe.cone_motion", {"translate", "tilt"}, "translate",
             "DEM: how the cone oscillates in TPO: translate (the whole cone moves sideways under the tip anchor) or "
             "tilt (the cone turns about the centre of its base, joined to the tip anchor by a ball of the cone's "
             "radius; the point's horizontal velocity is cycle.oscillation_velocity)",
             TEXT(probe.cone_motion)),

      Positive("ip.velocity", "m/s", 0.4, 100.0, "initial penetration velocity", REAL(ip.velocity)),
      Positive("ip.depth", "m", 0.34, 100.0, "cone-point depth at the end of the initial penetration",
               REAL(ip.depth)),
      Choice("ip.install", {"ip", "wished_in_place"}, "ip",
             "how the probe gets to ip.depth before the cycle: pushed (the initial penetration) or wished in place "
             "(the DEM removes the grains overlapping the closed probe and settles the bed around it). Both engines "
             "read it: without an IP, Q_S,max = 0 in the TAE target",
             TEXT(ip.install)),

      Positive("cycle.peak_velocity", "m/s", 0.02, 10.0, "SE constant radial velocity for F_S,r,peak",
               REAL(cycle.peak_velocity)),
      Positive("cycle.target_fraction", "-", 0.8, 1.0, "F_S,r,target / F_S,r,peak",
               REAL(cycle.target_fraction)),
      Integer("cycle.increments", 10, 1, 1000, "force increments in SE and TAE", INT(cycle.increments)),
      Positive("cycle.settle_velocity", "m/s", 0.001, 1.0, "an increment ends when |v| drops below this",
               REAL(cycle.settle_velocity)),
      Positive("cycle.tip_velocity", "m/s", 0.05, 10.0, "TPO tip penetration velocity v_p",
               REAL(cycle.tip_velocity)),
      Real("cycle.oscillation_velocity", "m/s", 1.0, 0.8, 0.0, false, 100.0, false,
           "TPO cone-point lateral velocity v_TO (0: no oscillation)", REAL(cycle.oscillation_velocity)),
      Real("cycle.oscillation_left", "s", 1.0, 0.025, 0.0, false, 10.0, false,
           "oscillation: duration of the leg to the left", REAL(cycle.oscillation_left)),
      Real("cycle.oscillation_right", "s", 1.0, 0.05, 0.0, false, 10.0, false,
           "oscillation: duration of the leg to the right", REAL(cycle.oscillation_right)),
      Real("cycle.oscillation_back", "s", 1.0, 0.025, 0.0, false, 10.0, false,
           "oscillation: duration of the leg back to the middle", REAL(cycle.oscillation_back)),
      Positive("cycle.contraction_velocity", "m/s", 0.1, 10.0, "SC and TAC radial velocity",
               REAL(cycle.contraction_velocity)),
      Positive("cycle.retraction_velocity", "m/s", 0.1, 10.0, "SR shaft velocity",
               REAL(cycle.retraction_velocity)),
      Positive("cycle.ER_S_max", "-", 0.5, 5.0, "C2: shaft expansion ratio limit", REAL(cycle.ER_S_max)),
      Positive("cycle.ER_T_max", "-", 0.5, 5.0, "C6: tip anchor expansion ratio limit", REAL(cycle.ER_T_max)),
      Positive("cycle.advance_max", "cone diameters", 1.0, 100.0, "C4: tip advance limit per cycle",
               REAL(cycle.advance_max)),
      Integer("cycle.cycles", 1, 1, 100000, "number of cycles to run (or until cycle.target_depth)",
              INT(cycle.cycles)),
      Real("cycle.target_depth", "m", 1.0, 0.0, 0.0, false, 1000.0, false,
           "stop when the cone point reaches this depth (0: run cycle.cycles)", REAL(cycle.target_depth)),

      // reduced-order model closures (docs/model.md): physical meaning, unit, bounds
      Choice("rom.cone_factor", {"yu_mitchell", "yasufuku_hyde", "vesic"}, "yu_mitchell",
             "cone resistance from the spherical cavity limit pressure, or Vesic (1977)", TEXT(rom.cone_factor)),
      Real("rom.shaft_stress_factor", "-", 1.0, 1.0, 0.05, false, 50.0, false,
           "K_s: radial stress on the shaft after IP = K_s sigma_h", REAL(rom.shaft_stress_factor)),
      Real("rom.tip_stress_fraction", "-", 1.0, 0.1, 0.0, false, 1.0, false,
           "chi_T: initial stress on the tip cylinder = max(sigma_h, chi_T p_lim,sphere)", REAL(rom.tip_stress_fraction)),
      Choice("rom.wedge_model", {"factor", "brinch_hansen"}, "factor",
             "shallow wedge cap on the shaft anchor: p_w = N_w sigma_v (rom.wedge_factor), or Brinch Hansen's (1961) "
             "ultimate lateral pressure K_q(phi, K0, z/D) sigma_v",
             TEXT(rom.wedge_model)),
      Real("rom.wedge_factor", "-", 1.0, 30.0, 1.0, false, 1000.0, false,
           "N_w: shallow passive-wedge cap on anchor pressure p_w = N_w sigma_v (rom.wedge_model = factor)",
           REAL(rom.wedge_factor)),

      Real("rom.wedge_sharpness", "-", 1.0, 4.0, 1.0, false, 50.0, false,
           "m: smooth minimum (p^-m + p_w^-m)^(-1/m) of cavity and wedge pressure", REAL(rom.wedge_sharpness)),
      Real("rom.wedge_mobilisation", "-", 1.0, 0.0, 0.0, false, 0.1, false,
           "delta_w: the wall movement that mobilises a capped anchor's response, over the anchor's length (p0 + "
           "(p - p0) tanh(2 u / (delta_w h)); passive earth pressure: about 0.01 dense, 0.02 medium, 0.04 loose sand; "
           "0: at once)",
           REAL(rom.wedge_mobilisation)),
      Real("rom.cone_wedge_factor", "-", 1.0, 100.0, 1.0, false, 5000.0, false,
           "N_c: shallow bearing cap on the cone resistance q_w = N_c sigma_v (smooth minimum; "
           "rom.cone_wedge_model = factor)",
           REAL(rom.cone_wedge_factor)),
      Choice("rom.cone_wedge_model", {"factor", "prandtl"}, "factor",
             "the cone's bearing cap q_w = N_c sigma_v: factor, N_c = rom.cone_wedge_factor; prandtl, the "
             "bearing factor N_q(phi) of Prandtl (1921) and Reissner (1924), exp(pi tan phi) tan^2(45 deg + phi/2)",
             TEXT(rom.cone_wedge_model)),
      Real("rom.peak_expansion", "-", 1.0, 0.25, 0.01, false, 0.5, false,
           "ER at which the constant-velocity expansion force is steady (F_S,r,peak)", REAL(rom.peak_expansion)),
      Positive("rom.relaxation_length", "m", 0.02, 10.0,
               "l_r: shaft anchor force relaxes as exp(-tip advance / l) during TPO; l = l_r at p0 = 1 kPa",
               REAL(rom.relaxation_length)),
      Real("rom.relaxation_exponent", "-", 1.0, 0.0, 0.0, false, 3.0, false,
           "n_l: l = l_r (p0 at the shaft's mid-depth / 1 kPa)^n_l (confinement resists the tip's disturbance)",
           REAL(rom.relaxation_exponent)),
      Real("rom.relaxation_residual", "-", 1.0, 0.0, 0.0, false, 0.99, false,
           "r_res: the share of the shaft anchor's force that the tip's advance leaves in TPO: "
           "r_res + (1 - r_res) exp(-tip advance / l) (friction fatigue; 0: it relaxes fully)",
           REAL(rom.relaxation_residual)),
      Choice("rom.oscillation_model", {"constant", "flow_rule"}, "constant",
             "the oscillating tip's resistance: constant, F_z = (1 - r_osc) Q_T; flow_rule, the rigid-plastic "
             "tip's resultant normal to (F_z/Q_T)^2 + (F_x/Q_x)^2 = 1 turns with its velocity (no factor)",
             TEXT(rom.oscillation_model)),
      Real("rom.oscillation_reduction", "-", 1.0, 0.5, 0.0, false, 0.99, false,
           "r_osc: tip resistance with oscillation = (1 - r_osc) Q_T (rom.oscillation_model = constant)",
           REAL(rom.oscillation_reduction)),
      Real("rom.lateral_cone_factor", "-", 1.0, 0.2, 0.0, false, 10.0, false,
           "f_x: lateral cone force F_Tcone,x = f_x q_c A_x (A_x the cone's side projection)",
           REAL(rom.lateral_cone_factor)),
      Positive("rom.mobilisation_length", "m", 0.004, 1.0,
               "delta_m: tip resistance mobilises as 1 - exp(-advance / delta_m)", REAL(rom.mobilisation_length)),
      Real("rom.added_mass_factor", "-", 1.0, 1.0, 0.0, false, 1000.0, false,
           "chi_m: soil mass moving with an anchor wall, in displaced-soil masses", REAL(rom.added_mass_factor)),
      Real("rom.damping_factor", "-", 1.0, 1.0, 0.001, false, 1000.0, false,
           "chi_c: anchor wall damping c = chi_c A sqrt(G rho_b) (shear-wave radiation)", REAL(rom.damping_factor)),
      Real("rom.interaction", "-", 1.0, 0.3, 0.0, false, 0.95, false,
           "iota: share of the tip anchor force lost when the shaft contracts fully (SC)", REAL(rom.interaction)),
      Choice("rom.tip_shaft_interaction", {"none", "elastic"}, "none",
             "the held shaft anchor while the tip anchor expands below it: none, it keeps its force; elastic, it "
             "loses what the tip's expansion relieves at its wall (the source method, rom/anchor.h)",
             TEXT(rom.tip_shaft_interaction)),
      Choice("rom.retraction_resistance", {"installation", "passive_entry"}, "installation",
             "the shaft's resistance in SR: installation, the IP's shaft friction and shoulder bearing at the "
             "shaft's depths, mobilised over rom.mobilisation_length; passive_entry, friction under the passive "
             "lateral stress K_p sigma_v on the length of shaft that has entered the soil around the neck "
             "(docs/model.md sec. 4, 'The shaft in SR')",
             TEXT(rom.retraction_resistance)),
      Integer("rom.quadrature_points", 4, 1, 20, "Gauss-Legendre points along an anchor's length",
              INT(rom.quadrature_points)),

      // DEM reference solver (docs/dem.md). Grain density, friction, mean size and the target
      // porosity are soil.particle_density, soil.friction, soil.d50 and soil.porosity.
      Positive("dem.grain_shear_modulus", "Pa", 32e9, 1e12, "grain shear modulus G (Table 1)",
               REAL(dem.grain_shear_modulus)),
      Real("dem.grain_poisson", "-", 1.0, 0.19, 0.0, false, 0.5, true, "grain Poisson's ratio nu (Table 1)",
           REAL(dem.grain_poisson)),
      Real("dem.restitution", "-", 1.0, 0.5, 0.0, true, 1.0, false,
           "normal coefficient of restitution e of grain-grain and grain-wall contacts (sets the Hertz damping)",
           REAL(dem.restitution)),
      Positive("dem.wall_shear_modulus", "Pa", 74e9, 1e12, "chamber wall shear modulus (steel, Table 1 probe row)",
               REAL(dem.wall_shear_modulus)),
      Real("dem.wall_poisson", "-", 1.0, 0.265, 0.0, false, 0.5, true, "chamber wall Poisson's ratio",
           REAL(dem.wall_poisson)),
      Real("dem.wall_friction", "-", 1.0, 0.0, 0.0, false, 2.0, false,
           "grain-chamber wall friction (0: frictionless boundaries, Sec. 2)", REAL(dem.wall_friction)),
      Real("dem.size_ratio", "-", 1.0, 1.5, 1.0, false, 10.0, false,
           "d_max / d_min: diameters uniform in [d_min, d_max] around each zone's mean diameter",
           REAL(dem.size_ratio)),
      RealList("dem.zone_radii", "-", "[0.2, 0.3143, 0.4571, 0.6, 1]", 0.0, true, 1.0, false,
               "PRM zones: outer radius of each zone / chamber radius, increasing, last = 1 (Sec. 2: 7, 4, 5, 5, 14 cm)",
               LIST(dem.zone_radii)),
      RealList("dem.zone_scales", "-", "[35, 53, 79, 95, 113]", 0.0, true, 1e4, false,
               "PRM particle scaling factor n_i of each zone: mean diameter = n_i soil.d50 dem.particle_scale",
               LIST(dem.zone_scales)),
      Real("dem.chamber_scale", "-", 1.0, 1.0, 0.0, true, 10.0, false,
           "compaction: the DEM chamber (and bed) is chamber_scale x chamber.diameter, chamber.height",
           REAL(dem.chamber_scale)),
      Real("dem.particle_scale", "-", 1.0, 1.0, 0.0, true, 100.0, false,
           "compaction: every particle diameter x particle_scale (on top of the zone factors)",
           REAL(dem.particle_scale)),
      Real("dem.stiffness_scale", "-", 1.0, 1.0, 0.0, true, 1.0, false,
           "compaction G_scale: grain and wall shear moduli x G_scale (dt ~ G_scale^-1/2, overlaps ~ G_scale^-2/3)",
           REAL(dem.stiffness_scale)),
      Real("dem.time_step_safety", "-", 1.0, 0.2, 0.0, true, 0.5, false,
           "time step = safety x Rayleigh time of the smallest grain", REAL(dem.time_step_safety)),
      Choice("dem.rotation", {"restricted", "free"}, "restricted",
             "grain rotation: fully restricted (Sec. 2) or free", TEXT(dem.rotation)),
      Real("dem.settle_friction", "-", 1.0, 0.1, 0.0, false, 2.0, false,
           "grain friction during the first settling (lower: denser bed), then soil.friction; <= soil.friction",
           REAL(dem.settle_friction)),
      Real("dem.porosity_tolerance", "-", 1.0, 0.02, 0.0, true, 0.2, false,
           "the bed is flagged (status porosity_off_target) when |core porosity - soil.porosity| exceeds this",
           REAL(dem.porosity_tolerance)),
      Real("dem.settle_ke_ratio", "-", 1.0, 1e-6, 0.0, true, 0.1, false,
           "a settling phase ends when kinetic energy / (total mass |g| mean diameter) < this",
           REAL(dem.settle_ke_ratio)),
      WithUnit(Integer("dem.settle_max_steps", 2000000, 1000, 2e9, "step limit of each settling phase",
                       INT(dem.settle_max_steps)), "steps"),
      Real("dem.insertion_fraction", "-", 1.0, 0.2, 0.0, true, 0.35, false,
           "solid fraction of the random insertion cloud above the floor", REAL(dem.insertion_fraction)),
      Real("dem.impact_overlap", "-", 1.0, 0.01, 0.0, true, 0.04, false,
           "deposition speed cap: grains move at most at the speed whose Hertz impact overlap is this x r_min",
           REAL(dem.impact_overlap)),
      Integer("dem.seed", 1, 0, 2147483647, "random seed of the insertion", INT(dem.seed)),
      Real("dem.prepare_gravity", "-", 1.0, 0.0, 0.0, false, kMaxN, false,
           "gravity multiple N the bed is prepared under, then taken to equilibrium under gravity.N (one "
           "assembly for every gravity, as the study's); 0: prepared under gravity.N",
           REAL(dem.prepare_gravity)),
      Real("dem.prepare_stiffness_scale", "-", 1.0, 0.0, 0.0, false, 1.0, false,
           "G_scale the assembly is prepared with (deposited and settled; cached under that key), then taken to "
           "equilibrium with dem.stiffness_scale before anything else runs; 0: prepared with dem.stiffness_scale",
           REAL(dem.prepare_stiffness_scale)),
      Integer("dem.threads", 0, 0, 1024, "OpenMP threads (0: all available); burrow dem --threads overrides",
              INT(dem.threads)),
      WithUnit(Integer("dem.checkpoint_every", 50000, 0, 2e9,
                       "checkpoint interval of the bed's settling and of the cycle (whole 2000-step chunks), written "
                       "atomically to the run folder (0: only when interrupted)",
                       INT(dem.checkpoint_every)), "steps"),
      WithUnit(Integer("dem.vtk_every", 0, 0, 2e9, "VTK particle snapshot interval (0: only the final bed)",
                       INT(dem.vtk_every)), "steps"),
      Real("dem.probe_stiffness_scale", "-", 1.0, 0.0, 0.0, false, 1.0, false,
           "G_scale of grains and walls while the probe moves (IP, cycle); the bed settles with "
           "dem.stiffness_scale (0: the same). Stiffer grains keep overlaps small where the probe jams them",
           REAL(dem.probe_stiffness_scale)),
      Real("dem.max_overlap", "-", 1.0, 0.05, 0.0, true, 0.5, false,
           "the run stops when a grain's overlap / radius exceeds this while the probe moves (Hertz assumes small "
           "overlaps; the bed's settling always uses 0.05)",
           REAL(dem.max_overlap)),
      Real("dem.peak_expansion", "-", 1.0, 0.5, 0.0, true, 5.0, false,
           "ER_S at which the constant-velocity expansion that gives F_S,r,peak stops if its force is not steady "
           "before (the study's functional limit C2)", REAL(dem.peak_expansion)),
      Real("dem.peak_steady_window", "-", 1.0, 0.05, 0.0, true, 5.0, false,
           "ER_S window of the peak test's steadiness: the largest force so far against the largest one window earlier",
           REAL(dem.peak_steady_window)),
      Real("dem.peak_steady_rise", "-", 1.0, 0.03, 0.0, false, 1.0, false,
           "the peak test's force is steady (F_S,r,peak found, the test stops) when it rose less than this fraction "
           "over the last dem.peak_steady_window (0: no test, the expansion runs to dem.peak_expansion)",
           REAL(dem.peak_steady_rise)),
      Real("dem.load_filter_time", "s", 1.0, 0.002, 0.0, false, 10.0, false,
           "time constant of the low-pass filter of the measured loads that the criteria C1-C10 test (0: none)",
           REAL(dem.load_filter_time)),
      Real("dem.servo_damping", "N s/m", 1.0, 0.0, 0.0, false, 1e9, false,
           "viscous damping of the anchors' force-controlled actuators (Newton's second law on the wall)",
           REAL(dem.servo_damping)),
      Real("dem.max_stage_time", "s", 1.0, 5.0, 0.0, true, 1e4, false,
           "a DEM cycle stage that has not ended after this simulated time stops the run (timeout)",
           REAL(dem.max_stage_time)),
      WithUnit(Integer("dem.record_every", 100, 0, 2e9,
                       "DEM cycle time-series spacing (0: no time series, only the stage table and works)",
                       INT(dem.record_every)), "steps"),
      Real("dem.freeze_distance", "m", 1.0, 0.0, 0.0, false, 100.0, false,
           "far-field freezing while the probe moves (IP, cycle; 0: off): a grain whose surface is farther than "
           "this from the probe's bounding cylinder, slower than dem.freeze_velocity and touching no faster "
           "grain does not move until it comes within this distance or a faster grain touches it",
           REAL(dem.freeze_distance)),
      Real("dem.freeze_velocity", "m/s", 1.0, 1e-3, 0.0, false, 1e3, false,
           "far-field freezing: a grain is frozen only when its speed is at most this", REAL(dem.freeze_velocity)),

      // DEM element tests of the scene's material (docs/soil_tests.md)
      Positive("soil_test.pressure", "Pa", 10e3, 1e9,
               "element test: confining pressure (triaxial), initial isotropic stress (oedometer)",
               REAL(soil_test.pressure)),
      Integer("soil_test.particles", 3000, 8, 1e7, "element test: grains in the sample", INT(soil_test.particles)),
      Integer("soil_test.zone", 1, 1, 100, "element test: the PRM zone (1 = next to the probe) whose grain sizes "
              "the sample has", INT(soil_test.zone)),
      Real("soil_test.axial_strain", "-", 1.0, 0.3, 0.0, true, 0.6, false,
           "element test: the triaxial compression ends at this axial strain", REAL(soil_test.axial_strain)),
      Real("soil_test.critical_window", "-", 1.0, 0.05, 0.0, true, 0.5, false,
           "element test: the critical state is the mean over the last this much axial strain",
           REAL(soil_test.critical_window)),
      Real("soil_test.inertial_number", "-", 1.0, 2.5e-3, 0.0, true, 0.1, false,
           "element test: loading rate, axial strain rate = I sqrt(p / rho_s) / d_mean (quasi-static: I << 0.01)",
           REAL(soil_test.inertial_number)),
      Positive("soil_test.oedometer_stress", "Pa", 500e3, 1e10, "element test: the oedometer loads to this vertical stress",
               REAL(soil_test.oedometer_stress)),
      Real("soil_test.probe_strain", "-", 1.0, 1e-5, 0.0, true, 1e-2, false,
           "element test: amplitude of the small-strain probes that give G0, K and nu", REAL(soil_test.probe_strain)),
      Real("soil_test.max_overlap", "-", 1.0, 0.15, 0.0, true, 0.5, false,
           "element test: the run stops when a grain's overlap / radius exceeds this", REAL(soil_test.max_overlap)),
      // where a parameter file's values came from (burrow calibrate writes them; no run reads them)
      Text("calibration.spec", "the calibration file that fitted these values (empty: not fitted)",
           TEXT(calibration.spec)),
      Text("calibration.targets", "the calibration's target quantities, comma-separated (reports mark them fitted)",
           TEXT(calibration.targets)),
      Text("calibration.gravities", "the gravities N at which the calibration fitted its targets, comma-separated "
           "(\"1/6, 15\")", TEXT(calibration.gravities)),
  };
}

#undef REAL
#undef INT
#undef TEXT
#undef LIST

std::string Num(double v) { return FormatValue(v); }

}  // namespace

std::string ParamDef::RangeText() const {
  if (kind == ParamKind::Choice) return "one of " + Join(choices, ", ");
  if (kind == ParamKind::Text) return "text";
  if (kind == ParamKind::RealList) {
    ParamDef element = *this;
    element.kind = ParamKind::Real;
    return "list, each " + element.RangeText();
  }
  std::string u = (unit == "-") ? "" : " " + unit;
  if (lower_open && upper == kInf) return "> " + Num(lower) + u;
  return std::string("in ") + (lower_open ? "(" : "[") + Num(lower) + ", " + Num(upper) +
         (upper_open ? ")" : "]") + u;
}

void ParamDef::Check(double value, const std::string& where) const {
  std::string u = (unit == "-") ? "" : " " + unit;
  std::string w = where.empty() ? "" : " (" + where + ")";
  if (!std::isfinite(value))
    throw InputError(key + " = " + Num(value) + w + ": must be a finite number " + RangeText() + " (" + doc + ")");
  if (kind == ParamKind::Integer && value != std::floor(value))
    throw InputError(key + " = " + Num(value) + w + ": must be an integer " + RangeText());
  bool low_bad = lower_open ? !(value > lower) : !(value >= lower);
  bool high_bad = upper_open ? !(value < upper) : !(value <= upper);
  if (low_bad || high_bad) {
    std::string why = (lower_open && lower == 0.0 && low_bad) ? "must be > 0" : "must be " + RangeText();
    throw InputError(key + " = " + Num(value) + u + w + ": " + why + " (" + doc + ")");
  }
}

const std::vector<ParamDef>& SceneParams() {
  static const std::vector<ParamDef> table = BuildTable();
  return table;
}

const ParamDef* FindParam(const std::string& key) {
  for (const auto& p : SceneParams())
    if (p.key == key) return &p;
  return nullptr;
}

std::vector<std::string> SceneParamKeys() {
  std::vector<std::string> keys;
  for (const auto& p : SceneParams()) keys.push_back(p.key);
  return keys;
}

}  // namespace burrow
