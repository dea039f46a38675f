// LIGGGHTS 3.8 input decks for burrow's DEM scenes (docs/liggghts.md). burrow does not
// grow a distributed layer of its own: a scene that needs more particles than a 2-core machine can
// carry is written as a LIGGGHTS deck, run with mpirun on a cluster, and read back
// (liggghts_results.h).
//
// The deck reproduces burrow's physics (contact.h, model.h) command by command:
//   atom types        1 grains, 2 chamber (floor plane and cylinder), 3 the probe's parts
//   materials         Young's modulus and Poisson's ratio per type; restitution and friction per
//                     pair as burrow mixes them (sqrt(e_i e_j), min(mu_i, mu_j))
//   contact           pair gran model hertz tangential history limitForce on (no tension, as
//                     HertzNormalForce); walls wall/gran with the same model
//   rotation          free: fix nve/sphere; restricted: fix nve (the angular velocities stay zero,
//                     no rotational update, as burrow with rotation_free = false)
//   time step, skin   burrow's dt (safety x Rayleigh time) and Verlet skin
//   bed               either burrow's settled bed as a data file, or LIGGGHTS inserts the PRM zones
//                     (fix insert/pack per annulus, each zone's uniform diameter range as five
//                     equally likely sizes) and settles them in burrow's two friction phases with
//                     burrow's stopping test E_kin / (M |g| d_mean) < dem.settle_ke_ratio and the
//                     deposition speed cap (fix nve/limit: restricted rotation only)
//   probe             one STL mesh per part (stl.h), placed and moved by fix mesh/surface ... move,
//                     fix move/mesh linear; the grains' force on each part from "stress on"
//   output            fix ave/time: per-part force averaged over every out_every steps with the
//                     time and the cone point's height, in forces.txt
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/scene.h"
#include "dem_reference/bed_prepare.h"
#include "dem_reference/probe.h"

namespace burrow::dem {

/// [m] the simulation box of a deck (LIGGGHTS boundary f f f: atoms outside are lost).
struct LiggghtsBox {
  double lo[3] = {0.0, 0.0, 0.0};
  double hi[3] = {0.0, 0.0, 0.0};
};

/// A LIGGGHTS data file (atom_style granular): every grain as atom type 1 with diameter, density,
/// position and velocity (and angular velocity); the box and the three atom types of the deck.
std::string LiggghtsDataFile(const DemState& state, double density, const LiggghtsBox& box, const std::string& title);

/// The deck's physics block (after read_data / create_box): neighbour skin, the materials of the
/// three atom types, the pair style, the time step, the model's walls and gravity. The model's
/// planes must be axis-aligned and its cylinders vertical (LIGGGHTS primitives; InputError
/// otherwise). `grain_friction` is the grain-grain friction to start with (settling phase 1).
std::string LiggghtsPhysics(const DemModel& model, double grain_friction);

/// The material-friction command alone (fix m_friction, replaced between the settling phases).
std::string LiggghtsFriction(const DemModel& model, double grain_friction);

/// The integrator: nve/sphere (free rotation) or nve (restricted); with speed_cap > 0 and
/// restricted rotation nve/limit with a step length of speed_cap x dt.
std::string LiggghtsIntegrator(const DemModel& model, double speed_cap);

/// What to export.
struct LiggghtsExportOptions {
  /// "bed" (insertion and settling only), "ip" (then the initial penetration) or "cycle" (then the
  /// six-stage cycle, liggghts_cycle.h)
  std::string stage = "ip";
  /// a settled burrow bed to start from (nullptr: the deck inserts and settles the bed itself)
  const DemState* bed = nullptr;
  double bed_surface = 0.0;   ///< [m] the bed's mean surface height (MeasureSettledBed), with `bed`
  int mesh_segments = 48;     ///< [-] sectors of the STL meshes around the axis (>= 8)
  int output_every = 0;       ///< [steps] force sample (averaging) interval; 0: about 400 samples over the IP
  int staves = 6;             ///< [-] staves per anchor (stage cycle)
};

/// A deck: its files and the numbers a reader needs to interpret its output.
struct LiggghtsDeck {
  struct File {
    std::string path;  ///< relative to the deck's folder
    std::string text;
  };
  std::vector<File> files;          ///< in.burrow, bed.data (with a bed), meshes/<part>.stl
  std::vector<std::string> parts;   ///< the meshes in output order (shaft, neck, tip, cone)
  int particles = 0;                ///< [-] grains in the deck
  double dt = 0.0;                  ///< [s] time step of the IP (the settling's may be larger: dem.probe_stiffness_scale)
  double ip_velocity = 0.0;         ///< [m/s] cone speed (downwards)
  double ip_depth = 0.0;            ///< [m] final cone-point depth below the surface
  double start_above_surface = 0.0; ///< [m] the cone point starts this high above the surface
  std::int64_t ip_steps = 0;        ///< [steps] of the initial penetration (0: none, the probe wished in place)
  bool wished_in_place = false;     ///< the cycle's probe is wished in place (ip.install), no IP
  std::int64_t wip_settle_max_steps = 0;  ///< [steps] at most, the settling around the wished-in-place probe
  int output_every = 0;             ///< [steps] force averaging interval
  std::int64_t settle_max_steps = 0;///< [steps] per settling phase (0: no settling, burrow's bed)
  std::int64_t settle_check = 0;    ///< [steps] between settling checks
  double surface = -1.0;            ///< [m] the bed surface when known at export (burrow's bed); -1: measured by the deck
  double probe_length = 0.0;        ///< [m] cone point to shaft top
  double cloud_height = 0.0;        ///< [m] height of the insertion cloud (0 with burrow's bed)
  LiggghtsBox box;
  // stage cycle (liggghts_cycle.h)
  std::vector<std::string> meshes;  ///< every mesh (the anchors' staves, neck, cone)
  int cycle_chunk = 0;              ///< [steps] between the stage machine's checks
  int staves = 0;                   ///< [-] per anchor
  double servo_velocity = 0.0;      ///< [m/s] the anchors' force control's largest velocity
  double peak_expansion = 0.0;      ///< [-] ER_S of the peak test
  long max_stage_chunks = 0;        ///< [-] timeout in chunks
  double advance_limit = 0.0;       ///< [m] C4
  long peak_test_chunks = 0;        ///< [chunks] the peak test, out and back (exact)
  std::array<long, 6> stage_max_chunks{};  ///< [chunks] the most each stage SE..TAC can take (LiggghtsCycleDeck)
};

/// The model of the initial penetration, as `burrow dem --stage ip` builds it: the bed's
/// real-friction model with the probe's material (the chamber wall's, friction probe.friction),
/// grain and wall G x dem.probe_stiffness_scale when that is > 0 (the time step follows), the
/// instability limit dem.max_overlap, far-field freezing dem.freeze_distance / dem.freeze_velocity.
DemModel IpModel(const Scene& scene, const BedSetup& setup);

/// Builds the deck for a validated scene and its bed set-up (throws InputError: a stage other than
/// bed/ip/cycle, too few mesh segments, an ip.depth the bed cannot hold).
LiggghtsDeck MakeLiggghtsDeck(const Scene& scene, const BedSetup& setup, const LiggghtsExportOptions& options);

}  // namespace burrow::dem
