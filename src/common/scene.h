// The scene: everything that defines one burrowing problem (chamber, soil, probe, gravity, the
// initial penetration, the cycle definition, model choices). Read from TOML, overridable with
// --set KEY=VALUE, validated once. SI units and radians inside; the scene file uses the units in
// the parameter table (docs/scenes.md lists them), converted here at the edge.
#pragma once

#include <string>
#include <vector>

#include "common/gravity.h"

namespace burrow {

// Field defaults live in the parameter table (params.cpp), not here: DefaultScene() applies them.
struct ChamberSpec {
  double diameter = {};  ///< [m] chamber diameter D_C
  double height = {};    ///< [m] chamber height H_C
};

struct SoilSpec {
  double particle_density = {};  ///< [kg/m3] grain density rho_s
  double porosity = {};            ///< [-] porosity n (or given as void ratio e)
  double relative_density = {};    ///< [-] D_r (Bolton's I_R)
  double d50 = {};              ///< [m] median grain size D_50
  std::string strength = {}; ///< "constant" phi, psi, or "bolton" (stress dependent)
  double phi = {};                  ///< [rad] peak friction angle (constant model)
  double psi = {};                  ///< [rad] dilation angle (constant model)
  double phi_cv = {};               ///< [rad] critical-state friction angle
  double bolton_Q = {};              ///< [-] Bolton's Q (10 for quartz sands)
  double bolton_R = {};              ///< [-] Bolton's R (1)
  std::string K0_model = {};     ///< "jaky" (1 - sin phi_cv) or "given"
  double K0 = {};                  ///< [-] earth pressure coefficient at rest, when given
  double G_ref = {};                ///< [Pa] small-strain shear modulus at p_ref
  double p_ref = {};                ///< [Pa] reference mean stress for G_ref
  double n_G = {};                   ///< [-] exponent of G(p) = G_ref (p/p_ref)^n_G
  double poisson = {};               ///< [-] drained Poisson's ratio of the soil skeleton
  double friction = {};           ///< [-] grain contact friction mu (TAE target (Q_S+Q_T)/mu)
};

struct ProbeSpec {
  double shaft_diameter = {};  ///< [m] original shaft diameter D_S
  double cone_diameter = {};   ///< [m] neck, tip and cone diameter d_c
  double shaft_length = {};     ///< [m] shaft (shaft anchor) length h_S
  double neck_length = {};     ///< [m] neck length h_N
  double tip_length = {};      ///< [m] tip cylinder (tip anchor) length h_TCyl
  double cone_angle = {};         ///< [rad] cone apex angle (60 deg in the study)
  double density = {};         ///< [kg/m3] probe material density rho_p
  double friction = {};          ///< [-] probe-soil friction mu_p
  std::string cone_motion = {};  ///< DEM: the cone's oscillation, "translate" or "tilt" (about its base on a ball joint)
};

struct IpSpec {
  double velocity = {};  ///< [m/s] constant initial penetration velocity
  double depth = {};    ///< [m] depth of the cone point at the end of IP
  std::string install = {};  ///< "ip" (pushed to ip.depth) or "wished_in_place" (installed, bed settled around it)
};

/// The self-burrowing cycle (Wang et al. 2024, section 3), one definition for both engines.
struct CycleSpec {
  double peak_velocity = {};        ///< [m/s] SE constant radial velocity giving F_S,r,peak
  double target_fraction = {};       ///< [-] F_S,r,target / F_S,r,peak
  int increments = {};                ///< [-] force increments in SE and TAE
  double settle_velocity = {};     ///< [m/s] an increment ends when |v| drops below this
  double tip_velocity = {};         ///< [m/s] TPO tip penetration velocity v_p
  double oscillation_velocity = {};  ///< [m/s] TPO cone-point lateral velocity v_TO
  double oscillation_left = {};    ///< [s] first leg (to the left)
  double oscillation_right = {};    ///< [s] second leg (to the right)
  double oscillation_back = {};    ///< [s] third leg (back to the middle)
  double contraction_velocity = {};  ///< [m/s] SC and TAC radial velocity
  double retraction_velocity = {};   ///< [m/s] SR shaft velocity
  double ER_S_max = {};              ///< [-] C2 shaft expansion limit
  double ER_T_max = {};              ///< [-] C6 tip anchor expansion limit
  double advance_max = {};           ///< [cone diameters] C4 tip advance limit
  int cycles = {};                     ///< [-] number of cycles (or until target depth)
  double target_depth = {};          ///< [m] stop when the cone point reaches this (0: off)
};

/// Closures and choices of the reduced-order model (docs/model.md, sec. 3-4). Every closure has
/// a physical meaning, a unit and bounds in the parameter table; calibration fits them.
struct RomSpec {
  std::string cone_factor = {};       ///< "yu_mitchell", "yasufuku_hyde" or "vesic"
  double shaft_stress_factor = {};    ///< [-] K_s: radial stress on the shaft after IP = K_s sigma_h
  double tip_stress_fraction = {};    ///< [-] chi_T: tip cylinder's initial stress = chi_T p_lim,sphere
  std::string wedge_model = {};       ///< "factor" (p_w = N_w sigma_v) or "brinch_hansen" (p_w = K_q sigma_v)
  double wedge_factor = {};           ///< [-] N_w: shallow passive-wedge cap p_w = N_w sigma_v (wedge_model "factor")
  double wedge_sharpness = {};        ///< [-] m of the smooth minimum (p^-m + p_w^-m)^(-1/m)
  double wedge_mobilisation = {};     ///< [-] delta_w: wall movement / anchor length mobilising a capped response (0: at once)
  double cone_wedge_factor = {};      ///< [-] N_c: shallow bearing cap on the cone q_w = N_c sigma_v
  std::string cone_wedge_model = {};   ///< "factor" (N_c = cone_wedge_factor) or "prandtl" (N_c = PrandtlBearingFactor)
  double peak_expansion = {};         ///< [-] ER at which the constant-velocity test force is steady
  double relaxation_length = {};      ///< [m] l_r: shaft force decays as exp(-advance / l) in TPO, at 1 kPa
  double relaxation_exponent = {};    ///< [-] n_l: l = l_r (p0,shaft / 1 kPa)^n_l (confinement resists disturbance)
  double relaxation_residual = {};    ///< [-] r_res: the shaft force relaxes to r_res, r_res + (1 - r_res) exp(-advance / l)
  std::string oscillation_model = {};  ///< "constant" (F_z = (1 - r_osc) Q_T) or "flow_rule" (rom/oscillation.h)
  double oscillation_reduction = {};  ///< [-] r_osc: Q_T with oscillation = (1 - r_osc) Q_T (model "constant")
  double lateral_cone_factor = {};    ///< [-] f_x: lateral cone force F_Tcone,x = f_x q_c A_x
  double mobilisation_length = {};    ///< [m] delta_m: Q_T mobilises as 1 - exp(-advance / delta_m)
  double added_mass_factor = {};      ///< [-] chi_m: soil mass moving with an anchor wall / displaced soil mass
  double damping_factor = {};         ///< [-] chi_c: anchor damping c = chi_c A sqrt(G rho_b) (radiation)
  double interaction = {};            ///< [-] iota: tip anchor force lost as the shaft contracts fully
  std::string retraction_resistance = {};  ///< "installation" (the IP's Q_S in SR) or "passive_entry" (PassiveEntryRate)
  std::string tip_shaft_interaction = {};  ///< "none" (the held shaft keeps its force in TAE) or "elastic" (TipShaftUnloadingStiffness)
  int quadrature_points = {};         ///< [-] Gauss-Legendre points along an anchor
};

/// The DEM reference solver's scene fields (dem_reference/, docs/dem.md). The grain density,
/// friction, mean size and the target porosity come from soil.* (particle_density, friction, d50,
/// porosity); the chamber from chamber.*; these are the DEM-only inputs.
struct DemSceneSpec {
  double grain_shear_modulus = {};  ///< [Pa] grain shear modulus G (Table 1: 32 GPa)
  double grain_poisson = {};        ///< [-] grain Poisson's ratio nu (Table 1: 0.19)
  double restitution = {};          ///< [-] normal coefficient of restitution (grain-grain and grain-wall)
  double wall_shear_modulus = {};   ///< [Pa] chamber wall shear modulus (steel, Table 1 probe: 74 GPa)
  double wall_poisson = {};         ///< [-] chamber wall Poisson's ratio (0.265)
  double wall_friction = {};        ///< [-] grain-chamber wall friction (0: frictionless, Sec. 2)
  double size_ratio = {};           ///< [-] d_max / d_min of the uniform diameter distribution in a zone
  std::vector<double> zone_radii;   ///< [-] PRM zone outer radii / chamber radius, increasing, last = 1
  std::vector<double> zone_scales;  ///< [-] PRM particle scaling factor per zone (mean d = n d50)
  double chamber_scale = {};        ///< [-] compaction: DEM chamber = chamber_scale x (D_C, H_C)
  double particle_scale = {};       ///< [-] compaction: every particle size x particle_scale
  double stiffness_scale = {};      ///< [-] compaction G_scale: grain and wall G x G_scale
  double time_step_safety = {};     ///< [-] dt = safety x Rayleigh time of the smallest grain
  std::string rotation = {};        ///< "restricted" (Sec. 2) or "free"
  double settle_friction = {};      ///< [-] grain friction during the first settling (then soil.friction)
  double porosity_tolerance = {};   ///< [-] |n_core - soil.porosity| allowed before the bed is flagged
  double settle_ke_ratio = {};      ///< [-] settled when E_kin / (M |g| d_mean) < this
  int settle_max_steps = {};        ///< [steps] per settling phase
  double insertion_fraction = {};   ///< [-] solid fraction of the dilute insertion cloud
  double impact_overlap = {};       ///< [-] deposition speed cap: Hertz impact overlap / r_min at the cap
  int seed = {};                    ///< [-] insertion random seed
  double prepare_gravity = {};      ///< [-] N the bed is prepared under, then taken to equilibrium under gravity.N (0: gravity.N)
  double prepare_stiffness_scale = {};  ///< [-] G_scale the bed is prepared with, then taken to equilibrium with stiffness_scale (0: the same)
  int threads = {};                 ///< [-] OpenMP threads (0: all); --threads overrides
  int checkpoint_every = {};        ///< [steps] checkpoint interval, bed and cycle (0: when interrupted)
  int vtk_every = {};               ///< [steps] VTK snapshot interval (0: only the final bed)
  double probe_stiffness_scale = {};  ///< [-] G_scale while the probe moves (0: dem.stiffness_scale)
  double max_overlap = {};          ///< [-] overlap / radius limit while the probe moves
  double peak_expansion = {};       ///< [-] ER_S where the constant-velocity expansion for F_S,r,peak stops if not steady
  double peak_steady_window = {};   ///< [-] ER_S window of the peak test's steadiness criterion
  double peak_steady_rise = {};     ///< [-] relative rise over the window below which the force is steady (0: no test)
  double load_filter_time = {};     ///< [s] low-pass time constant of the loads the criteria test
  double servo_damping = {};        ///< [N s/m] actuator damping of the force-controlled anchors
  double max_stage_time = {};       ///< [s] simulated time limit of one DEM cycle stage
  int record_every = {};            ///< [steps] DEM cycle time-series spacing (0: none)
  double freeze_distance = {};      ///< [m] far-field freezing distance from the probe (0: off)
  double freeze_velocity = {};      ///< [m/s] far-field freezing: only grains at most this fast freeze
};

/// The element tests of the scene's DEM material (burrow dem --stage triaxial|oedometer,
/// dem_reference/element_test.h, docs/soil_tests.md). The material itself is the scene's: soil.*
/// and dem.* (grains, stiffness, rotation, settle friction, insertion fraction, seed).
struct SoilTestSpec {
  double pressure = {};          ///< [Pa] confining pressure (triaxial); initial isotropic stress (oedometer)
  int particles = {};            ///< [-] grains in the sample
  int zone = {};                 ///< [-] PRM zone (1-based) whose grain sizes the sample has
  double axial_strain = {};      ///< [-] the triaxial compression ends at this axial strain
  double critical_window = {};   ///< [-] the critical state: the last this much axial strain
  double inertial_number = {};   ///< [-] loading rate: axial strain rate = I sqrt(p / rho_s) / d_mean
  double oedometer_stress = {};  ///< [Pa] the oedometer loads to this vertical stress
  double probe_strain = {};      ///< [-] amplitude of the small-strain probes (G0, K, nu)
  double max_overlap = {};       ///< [-] overlap / radius limit of the test
};

/// Where a parameter file's values came from, written into it by burrow calibrate (empty: the
/// values were not fitted by a calibration). Changes no run; reports say which of their comparisons
/// were the calibration's own targets (fitted, in-sample) and which were not (predicted).
struct CalibrationRecord {
  std::string spec;               ///< the calibration file
  std::string targets;            ///< its target quantities, comma-separated
  std::string gravities;          ///< the gravities N it fitted them at, comma-separated ("1/6, 15")
};

struct Scene {
  std::string title;  ///< free text
  Gravity gravity;      ///< resolved from gravity.N, gravity.g or gravity.body
  ChamberSpec chamber;
  SoilSpec soil;
  ProbeSpec probe;
  IpSpec ip;
  CycleSpec cycle;
  RomSpec rom;
  DemSceneSpec dem;
  SoilTestSpec soil_test;
  CalibrationRecord calibration;
};

/// Where a resolved value came from, for the "resolved inputs" listing.
enum class ValueSource { Default, File, Override };

struct ResolvedValue {
  std::string key;   ///< dotted path
  std::string text;  ///< value in scene-file units, as text
  std::string unit;  ///< scene-file unit
  ValueSource source;
};

struct LoadedScene {
  Scene scene;
  std::vector<ResolvedValue> values;  ///< every parameter with its resolved value, table order
  std::string path;                   ///< the file read ("" when built from text)
};

/// The paper's defaults, all valid (tested).
Scene DefaultScene();

/// Reads a scene file, applies --set overrides ("key=value", value in TOML syntax or a bare
/// word), validates. Throws InputError with one line naming the file, key, value and constraint.
LoadedScene LoadScene(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same from TOML text (`origin` names it in messages).
LoadedScene LoadSceneFromString(const std::string& toml_text, const std::string& origin,
                                const std::vector<std::string>& overrides = {});

/// Reads a parameter file (a TOML scene fragment, e.g. a calibration result) as "key=value"
/// assignments in --set syntax, to be applied after the scene file and before --set overrides.
/// Keys are checked against the parameter table (unknown keys are errors naming the file).
std::vector<std::string> ReadParameterFile(const std::string& path);

/// LoadScene with parameter files applied first, then the --set overrides.
LoadedScene LoadSceneWithParams(const std::string& path, const std::vector<std::string>& param_files,
                                const std::vector<std::string>& overrides = {});

/// The resolved scene as a complete TOML document (every key, scene-file units): a run's output
/// folder keeps it so the run can be repeated exactly.
std::string SceneToToml(const LoadedScene& loaded);

/// Cross-field checks on a scene built in code (LoadScene calls it too).
void ValidateScene(const Scene& scene);

}  // namespace burrow
