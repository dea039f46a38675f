// The immutable DEM model: a validated scene spec (materials, walls of wall.h, gravity, options) and
// the solver constants derived from it once (pair constants via contact.h, time step, skin, cell size).
// MuJoCo-style split: DemModel (const) + DemState (plain data, particles.h) + DemWorkspace
// (caller-owned scratch, engine.h).
#pragma once

#include <vector>

#include "dem_reference/contact.h"
#include "dem_reference/wall.h"

namespace burrow::dem {

/// The scene as a user describes it. Defaults are valid (tested).
struct DemSpec {
  /// grain material; default: quartz sand of the study's Table 1 (G = 32 GPa, nu = 0.19, 2650 kg/m3)
  Material grain = MaterialFromShearModulus(32e9, 0.19, 2650.0, 0.5, 0.275);
  /// wall material; default: steel (G = 74 GPa, nu = 0.265, 8050 kg/m3)
  Material wall = MaterialFromShearModulus(74e9, 0.265, 8050.0, 0.5, 0.35);
  /// probe material (its friction is the probe-soil friction mu_p); default: steel, mu_p = 0.35
  Material probe = MaterialFromShearModulus(74e9, 0.265, 8050.0, 0.5, 0.35);
  double r_min = 1e-3;  ///< [m] smallest particle radius in the scene (> 0); sets the time step
  double r_max = 1e-3;  ///< [m] largest particle radius (>= r_min); sets the cell size
  double gravity[3] = {0.0, 0.0, -9.81};  ///< [m/s2] gravitational acceleration (any value)
  bool rotation_free = true;  ///< false: rotation fully restricted, no rotational arrays or updates
  /// [-] time step = safety x Rayleigh time of the smallest particle, in (0, 1]. Default 0.2: the
  /// common DEM choice (LIGGGHTS warns above ~0.2-0.3 T_R); it resolves a Hertz impact with >= ~40 steps.
  double time_step_safety = 0.2;
  double skin_ratio = 0.3;  ///< [-] Verlet skin as a multiple of r_max (> 0)
  /// [-] instability: a contact overlap beyond this fraction of the smaller radius stops the run
  double max_overlap_ratio = 0.05;
  /// [m] far-field freezing, 0 = off (engine.h): while a probe is in the run, a grain whose surface
  /// is farther than this from the probe's bounding cylinder (from every moving part) and slower
  /// than freeze_velocity does not move; it thaws when it comes within this distance (>= 0)
  double freeze_distance = 0.0;
  double freeze_velocity = 0.0;  ///< [m/s] a grain is frozen only when |v| <= this (>= 0)
  std::vector<PlaneWall> planes;        ///< analytic plane walls
  std::vector<CylinderWall> cylinders;  ///< analytic chamber cylinders (inside)
};

/// Validates a spec; throws InputError naming the field, value with unit and the rule.
void ValidateDemSpec(const DemSpec& spec);

struct DemModel {
  DemSpec spec;          ///< the validated spec (walls normalised)
  PairConstants grain;   ///< particle-particle constants (from MakeContactPair)
  PairConstants wall;    ///< particle-wall constants (from MakeWallPair)
  PairConstants probe;   ///< particle-probe constants (from MakeWallPair with the probe material)
  bool tangential = false;       ///< particle-particle tangential history needed (mu > 0)
  bool wall_tangential = false;  ///< particle-wall tangential history needed (mu_w > 0)
  bool probe_tangential = false; ///< particle-probe tangential history needed (mu_p > 0)
  double rayleigh_time = 0.0;    ///< [s] Rayleigh time of the smallest particle
  double dt = 0.0;               ///< [s] time step = time_step_safety * rayleigh_time
  double skin = 0.0;             ///< [m] Verlet skin
  double cell_size = 0.0;        ///< [m] cell edge: 2 r_max + skin
  int n_walls() const { return int(spec.planes.size() + spec.cylinders.size()); }
};

/// Builds the model from a spec (validates it first; throws InputError).
DemModel BuildDemModel(const DemSpec& spec);

}  // namespace burrow::dem
