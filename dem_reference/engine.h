// The DEM step loop: velocity Verlet over spheres with Hertz-Mindlin contacts (contact.h), analytic
// walls (model.h), cell lists with a Verlet skin and OpenMP over particles.
//
// One step (LAMMPS/LIGGGHTS order):
//   v += dt/2 F/m (w += dt/2 T/I); x += dt v; rebuild the contact list if any particle moved more
//   than skin/2 since the last rebuild; F, T = contact + wall + gravity forces at the new x and the
//   half-step v; v += dt/2 F/m (w += dt/2 T/I).
// Determinism: every pair force is computed once; each particle sums its contributions in one fixed
// order (gravity, the pairs naming it, its own half-list row, walls) whatever the thread count:
// threads sweep contiguous blocks of the sorted particles accumulating F_i and F_j directly, and
// only the pairs that cross a block boundary go through a pair buffer (engine.cpp ComputeForces).
// Bit-identical for any thread count. No atomics, no per-thread force arrays.
// Tangential contact (LIGGGHTS hertz/history): the displacement xi is rotated into the current
// tangent plane keeping its length, incremented by v_t dt; F_t = -S_t xi - g_t v_t, capped at
// mu F_n (then xi is reset to match the capped force). Lever arm to the contact point: r - delta/2.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem_reference/model.h"
#include "dem_reference/particles.h"

namespace burrow::dem {

/// Scratch owned by the caller: cells, the thread blocks of the force sweep with their cross-block
/// pair buffers, the previous contact list for carrying history. Sized before the step loop; growth
/// is counted in the summary. A workspace belongs to one state (it mirrors the state's contact list).
struct DemWorkspace {
  std::vector<int> cell_start, cell_items, particle_cell, row_count;
  std::vector<int> block_start;  ///< [blocks+1] first particle of each thread block
  std::vector<int> cross_start;  ///< [N] first entry of row i whose j lies in a later block
  std::vector<int> tr_offset, tr_pair, tr_fill;  ///< cross entries naming each particle (CSR, ascending)
  std::vector<double> pfx, pfy, pfz;            ///< [N] force on i per cross entry
  std::vector<double> pcx, pcy, pcz;            ///< [N] n x F_i per cross entry (rotation only)
  std::vector<double> pdelta;                   ///< [m] overlap per cross entry; < 0: not touching
  int blocks = 0;                               ///< thread blocks the cross structure was built for
  ContactList old;                              ///< previous list while carrying history
  std::int64_t growth = 0;                      ///< capacity growths inside the step loop
};

enum class DemStatus { kOk, kStoppedByObserver, kExcessiveOverlap, kNonFinite };

/// Options of one DemAdvance call.
struct DemRunOptions {
  std::int64_t n_steps = 1;  ///< steps to take (>= 0)
  int threads = 0;           ///< OpenMP threads; 0 = the OpenMP default
  /// fewer threads for small scenes: at most N / min_particles_per_thread threads (>= 1)
  int min_particles_per_thread = 256;
  /// called every observe_every steps after the step; return false to stop (status kStoppedByObserver)
  std::function<bool(const DemState&)> observer;
  std::int64_t observe_every = 1;
};

struct DemSummary {
  DemStatus status = DemStatus::kOk;
  std::string message;           ///< empty when kOk
  std::int64_t steps = 0;        ///< steps taken by this call
  std::int64_t rebuilds = 0;     ///< contact-list rebuilds by this call
  std::int64_t growth = 0;       ///< buffer capacity growths in the loop (0 when reserved enough)
  std::int64_t contacts = 0;     ///< particle-particle contacts with overlap > 0 at the end
  double max_overlap_ratio = 0;  ///< [-] largest delta / min(r_i, r_j) seen (incl. walls)
  double wall_time = 0;          ///< [s]
  std::string BriefReport() const;
};

/// Advances the state by options.n_steps steps of model.dt. Never throws on numerical trouble:
/// excessive overlap or non-finite values stop the loop and are reported in the summary.
DemSummary DemAdvance(const DemModel& model, DemState& state, DemWorkspace& ws, const DemRunOptions& options);

/// Periodic spatial sorting for cache locality: reorders the particles by cell (z, y, x) so that
/// neighbours are close in memory, keeping the tangential history (remapped, sign flipped where the
/// pair order changes) and the forces. Particle identity is kept in DemState::id. Allocates: call it
/// between DemAdvance calls (e.g. every 10^4 steps of a settling bed), not inside the step loop.
void SortParticles(const DemModel& model, DemState& state, DemWorkspace& ws, int threads = 0);

/// Energy and momentum bookkeeping (not a hot path).
struct DemEnergy {
  double kinetic = 0;        ///< [J] translational + rotational
  double gravitational = 0;  ///< [J] -sum m g . x
  double elastic = 0;        ///< [J] Hertz normal (8/15 E* sqrt(R*) delta^5/2) + tangential 1/2 S_t |xi|^2
  double momentum[3] = {0, 0, 0};          ///< [kg m/s]
  double angular_momentum[3] = {0, 0, 0};  ///< [kg m2/s] about the origin, incl. spin
};
DemEnergy ComputeEnergy(const DemModel& model, const DemState& state);

}  // namespace burrow::dem
