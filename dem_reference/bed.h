// Bed preparation in the chamber: random non-overlapping insertion of polydisperse spheres inside a
// vertical cylinder above a floor (one size range per PRM radial zone), settling under the scene's
// gravity until the kinetic energy ratio falls below a threshold, and the measurements of a settled
// bed (porosity in a core region, coordination number, vertical and horizontal stress profiles, K0).
// The scene-driven preparation (two friction phases, cache, checkpoints) is bed_prepare.h.
#pragma once

#include <cstdint>
#include <vector>

#include "dem_reference/engine.h"

namespace burrow::dem {

/// A column to prepare. The chamber (cylinder + floor plane z = 0) comes from the model's walls;
/// the model must have r_min/r_max covering the size distribution.
struct BedSpec {
  int n_particles = 500;             ///< [-] particles to insert (> 0)
  double chamber_radius = 0.0;       ///< [m] inner radius; insertion keeps rho <= radius - r
  double insertion_fraction = 0.25;  ///< [-] solid fraction of the insertion region, in (0, 0.35]
  std::uint32_t seed = 1;            ///< RNG seed (radii uniform in [r_min, r_max], positions uniform)
  /// [-] settled when kinetic energy / (total mass |g| mean diameter) stays below this
  double ke_ratio_stop = 1e-6;
  std::int64_t check_every = 200;     ///< [steps] between stopping checks
  std::int64_t max_steps = 2000000;   ///< [steps] give up after this many
  std::int64_t sort_every = 20000;    ///< [steps] between spatial sorts (SortParticles)
  /// [m/s] deposition speed cap (0: off): after every check_every steps, faster grains are slowed to
  /// this speed, so that impacts stay within the Hertz overlap this speed gives (see SpeedForImpactOverlap)
  double speed_cap = 0.0;
};

struct BedSummary {
  DemSummary run;              ///< the settling run's summary
  bool settled = false;        ///< stopping criterion reached
  double ke_ratio = 0.0;       ///< [-] final kinetic energy ratio
  double bed_height = 0.0;     ///< [m] height below which the bulk density is measured (see cpp)
  double bulk_density = 0.0;   ///< [kg/m3] solid mass below bed_height / (pi R_c^2 bed_height)
  double porosity = 0.0;       ///< [-] 1 - bulk_density / grain density
  double coordination = 0.0;   ///< [-] mean contacts per particle (particle-particle, x2 / N)
};

/// Random sequential insertion: positions uniform in the cylinder of height n V / (fraction A),
/// rejecting overlaps. Throws InputError when the region cannot hold the particles.
DemState InsertColumn(const DemModel& model, const BedSpec& bed);

/// Settles a state under the model's gravity; stops on the kinetic energy ratio.
BedSummary SettleColumn(const DemModel& model, const BedSpec& bed, DemState& state, DemWorkspace& ws,
                        int threads = 0);

/// [m/s] the approach speed at which an elastic Hertz impact of two grains of radius r [m] (or of a
/// grain on the model's wall, whichever is stiffer) reaches a peak overlap of overlap_ratio x r.
/// For Hertz contacts delta_max / r depends on speed and material only, not on r.
double SpeedForImpactOverlap(const DemModel& model, double r, double overlap_ratio);

/// Slows every grain faster than cap [m/s] to cap (direction kept); returns how many were slowed.
/// Marks the forces stale (the dashpots depend on velocity), keeps the contact list.
int CapSpeeds(DemState& state, double cap);

/// [J] translational + rotational kinetic energy (cheap; no contact terms).
double KineticEnergy(const DemState& state);

/// [N] sum over the grains of |total force| (contacts, walls, gravity) at the state's positions: 0 in
/// static equilibrium (rattlers carry none). Needs state.forces_valid.
double NetForceSum(const DemState& state);

/// One PRM zone of the chamber: an annulus with its own uniform diameter range.
struct PrmZone {
  double r_inner = 0.0;  ///< [m] inner radius of the annulus (0 for the central zone)
  double r_outer = 0.0;  ///< [m] outer radius
  double d_min = 0.0;    ///< [m] smallest diameter in the zone
  double d_max = 0.0;    ///< [m] largest diameter in the zone
  int count = 0;         ///< [-] particles to insert in this zone
};

/// [m] a zone's diameter range: uniform in [d_min, size_ratio d_min] around the mean d_mean [m]
/// (d_min = 2 d_mean / (1 + size_ratio)); sets *d_min and *d_max.
inline void ZoneDiameters(double d_mean, double size_ratio, double* d_min, double* d_max) {
  *d_min = 2.0 * d_mean / (1.0 + size_ratio);
  *d_max = size_ratio * *d_min;
}

/// [m3] mean volume of a sphere whose diameter is uniform in [d_min, d_max].
double MeanSphereVolume(double d_min, double d_max);

/// Random sequential insertion per zone: the centres of zone k lie in its annulus (r_inner + r <=
/// rho <= r_outer - r) at heights uniform in [r, H - r], H = total solid volume / (fraction x chamber
/// area) + largest diameter; diameters uniform in [d_min, d_max]; no overlaps. The particles are
/// inserted zone by zone (outermost first, large grains first within a zone), so particle id k
/// belongs to zone zone_of_id[k]. Throws InputError when a zone cannot hold its particles.
DemState InsertZones(const DemModel& model, const std::vector<PrmZone>& zones, double chamber_radius,
                     double insertion_fraction, std::uint32_t seed, std::vector<int>* zone_of_id);

/// A settled bed's measurements (static: contact forces from the elastic Hertz and Mindlin springs,
/// dashpots left out). SI units; stresses positive in compression.
struct BedMeasurement {
  double surface_height = 0;  ///< [m] h: total solid volume / ((1 - n_section) chamber area)
  double top_height = 0;      ///< [m] highest grain top
  double porosity = 0;        ///< [-] n in the core region (see MeasureBed)
  /// [-] n over the whole cross-section at the core's heights (incl. the looser layer at the wall):
  /// what the weight per area follows, so h and rho_b g (h - z) use it
  double porosity_section = 0;
  std::vector<double> zone_porosity;  ///< [-] n in the core region's part of each zone (NaN-free: -1 if empty)
  double bulk_density = 0;    ///< [kg/m3] rho_b = (1 - n) rho_s in the core region
  double coordination = 0;    ///< [-] Z: 2 x grain-grain contacts with overlap > 0 / N (all grains)
  double coordination_core = 0;  ///< [-] Z of grains whose centres lie in the core region (walls not counted)
  double rattler_fraction = 0;   ///< [-] share of core grains with fewer than 2 contacts
  double mean_overlap_ratio = 0; ///< [-] mean delta / min(r_i, r_j) over grain-grain contacts
  double max_overlap_ratio = 0;  ///< [-] largest delta / min(r_i, r_j)
  struct Level {
    double z = 0;              ///< [m] slab centre height above the floor
    double depth = 0;          ///< [m] h - z
    double sigma_v_plane = 0;  ///< [Pa] vertical force of the contacts crossing z / chamber area
    double sigma_v_weight = 0; ///< [Pa] |g| x mass of the grains with centres above z / chamber area
    double sigma_v = 0;        ///< [Pa] sigma_zz of the contact stress tensor in the core slab
    double sigma_h = 0;        ///< [Pa] (sigma_xx + sigma_yy) / 2 of the same tensor
    double sigma_r_wall = 0;   ///< [Pa] radial stress on the chamber wall over the slab's height
    double rho_b_g_depth = 0;  ///< [Pa] (1 - n_section) rho_s |g| (h - z): the hydrostatic reference
  };
  std::vector<Level> levels;  ///< slabs of equal height from the floor to h
  double K0 = 0;       ///< [-] mean sigma_h / sigma_v (contact tensor, core) over slabs in [0.25 h, 0.75 h]
  double K0_wall = 0;  ///< [-] mean sigma_r_wall / sigma_v_plane over the same slabs
  double stress_ratio_min = 0, stress_ratio_max = 0;  ///< [-] sigma_v_plane / rho_b g (h - z), same slabs
};

/// Options of MeasureBed: where the core region is.
struct MeasureOptions {
  double wall_margin = 0;    ///< [m] core region: rho <= chamber_radius - wall_margin
  double bottom_margin = 0;  ///< [m] core region: z >= bottom_margin
  double top_margin = 0;     ///< [m] core region: z <= h - top_margin
  int levels = 10;           ///< [-] slabs of the stress profile
  double sample_spacing = 0; ///< [m] porosity sampling grid (0: d_min / 5, at most ~4e6 points)
  std::uint32_t seed = 7;    ///< jitter of the porosity sample points
};

/// Measures a settled bed in a cylindrical chamber of radius chamber_radius [m] with its floor at
/// z = 0. zones (may be empty: one zone) give the per-zone porosities. Porosity: share of jittered
/// grid points of the core region outside every grain. Stress tensor (Love-Weber):
/// sigma_ab = 1/V sum_c f_a l_b over the contacts whose contact point lies in the slab's core
/// part (f the force on j from i, l = x_j - x_i).
BedMeasurement MeasureBed(const DemModel& model, const DemState& state, double chamber_radius,
                          const std::vector<PrmZone>& zones, const MeasureOptions& options);

/// [Pa] vertical stress sigma_zz at each height in z_levels: the vertical force carried by the
/// contacts whose centres straddle the level, over the chamber area (static equilibrium).
std::vector<double> VerticalStressProfile(const DemModel& model, const DemState& state, double chamber_radius,
                                          const std::vector<double>& z_levels);

}  // namespace burrow::dem
