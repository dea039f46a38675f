// The burrowing cycle in a LIGGGHTS 3.8 deck (docs/liggghts.md, "The cycle"): the probe as meshes
// whose anchors are staves, the initial penetration, a constant-velocity shaft expansion for
// F_S,r,peak, and the six stages with their end criteria as a stage machine of the deck's own
// (label / jump / if around short runs), from the scene's cycle.* keys.
//
// LIGGGHTS cannot deform a mesh (move/mesh moves meshes rigidly), so each anchor (the shaft and the
// tip cylinder) is `staves` closed wedges of 2 pi / staves (stl.h MeshStave), each its own
// mesh/surface/stress moved by move/mesh linear/variable at the anchor's radial velocity along its
// own mid-angle: together they are the anchor's cylinder at rest and open by gaps of
// 2 u sin(pi / staves) as it expands. The anchor's radial force is the sum of the staves' forces
// along their mid-angles.
//
// The cone's oscillation (probe.cone_motion): "translate" moves the cone mesh sideways by
// move/mesh linear/variable; "tilt" turns it, joined to its ball (stl.h MeshPart), about the centre
// of its base by move/mesh rotate/variable superposed on the linear move (LIGGGHTS carries the second
// move's origin along with the first), at d tilt / dt = v_x / (h_cone cos(tilt)) so that its point
// follows the oscillation's schedule as in burrow's DEM.
//
// The deck runs in chunks of `chunk` steps (dem.load_filter_time / dt: the chunk mean of the loads,
// fix ave/time, stands in for burrow's low-pass filter). Every velocity is constant over a chunk
// (the cone's oscillation aside, a formula of the step), so the displacements and the works follow
// exactly from the chunk means. Force control is a sampled servo: for each chunk an anchor's radial
// velocity is
//   v_r = clamp(gain (F_app - F_r), +-v_max),  v_max = cycle.peak_velocity,
// F_r the last chunk's mean, gain = 0.2 / (K T_chunk) with K the soil's secant stiffness at the end
// of the peak test (F_S,r,peak / u_peak; the tip anchor's scaled by its wall area): each chunk closes
// about a fifth of the force error, and the velocity falls to zero as the soil's force reaches F_app.
// Between chunks the deck tests the stage's criteria (cycle_rules.h) on the chunk means (C3 and the
// tip target, with the cone oscillating, on the chunks' mean Q_T over each completed period:
// PeriodMean) and switches stages, each switch a "burrow: stage NAME end CRITERION key value ..."
// line in the log.
//
// The cost probe: with the deck's index variable cycle_probe_chunks N > 0 the deck runs, after the
// IP, N chunks of the peak test's expansion with every mesh, prints each chunk's loop time and the
// time per step ("burrow: cycle probe ..."), and stops (liggghts_job.h, kLiggghtsCycleStepOverhead).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/scene.h"
#include "dem_reference/probe.h"

namespace burrow::dem {

/// What the cycle's deck text needs besides the scene.
struct LiggghtsCycleInput {
  double dt = 0.0;              ///< [s] the probe stages' time step
  double start_above_surface = 0.0;  ///< [m] the cone point starts this high above the surface (IP)
  double grain_diameter_max = 0.0;   ///< [m] the largest grain (the shaft meets grains a grain above the surface)
  bool rotation_free = false;   ///< the grains rotate (the settling's kinetic energy counts the rotation)
  int mesh_segments = 48;       ///< [-] sectors around the axis of the solid parts (neck, cone)
  int staves = 6;               ///< [-] staves per anchor
  int ip_output_every = 5;      ///< [steps] forces.txt averaging interval of the IP (a multiple of ip_sample_every)
  /// [steps] the loads are sampled every so many steps (forces.txt, the chunk means): each read of a
  /// mesh's force is a reduction over the ranks, and the staves make many meshes
  int ip_sample_every = 5;
  int cycle_sample_every = 10;
};

/// The numbers the deck was built with (deck.json "cycle").
struct LiggghtsCycleDeck {
  std::string text;                ///< the deck from the probe's meshes on (after the bed and physics)
  std::vector<std::string> parts;  ///< the output parts of forces.txt: shaft, neck, tip, cone (staves summed)
  std::vector<std::string> meshes; ///< every mesh's name (shaft_1.., neck, tip_1.., cone)
  std::vector<std::pair<std::string, std::string>> files;  ///< meshes/<mesh>.stl and their text
  int chunk = 0;                   ///< [steps] between the stage machine's checks
  int staves = 0;                  ///< [-]
  double servo_velocity = 0.0;     ///< [m/s] v_max of the anchors' force control
  double peak_expansion = 0.0;     ///< [-] ER_S of the constant-velocity expansion
  long max_stage_chunks = 0;       ///< [-] dem.max_stage_time in chunks (timeout)
  double advance_limit = 0.0;      ///< [m] C4: cycle.advance_max cone diameters (AdvanceLimit)
  double neck_hidden = 0.0;        ///< [m] the neck's length inside the closed shaft (slides out in TPO)
  /// [chunks] the peak test: out to dem.peak_expansion at cycle.peak_velocity and back, the last chunk
  /// of each way landing on its end (exact; the alignment of the step to a whole chunk before it, at
  /// most one chunk, not counted)
  long peak_test_chunks = 0;
  /// [chunks] the most chunks each stage (SE, TPO, TAE, SC, SR, TAC) can take in the deck: SE and TAE
  /// (force control) the timeout; TPO, SC, SR and TAC move at a constant velocity to a limit they
  /// cannot pass (the advance limit; the largest expansion, ER_max x the radius plus one chunk at the
  /// servo's largest velocity), so the chunks to that limit, at most the timeout
  std::array<long, 6> stage_max_chunks{};
};

/// Throws InputError (one line naming the key, its value and what is allowed) when the scene asks for
/// a cycle this deck cannot run: ip.install other than "ip" or "wished_in_place", probe.cone_motion
/// other than "translate" or "tilt", cycle.cycles other than 1, staves outside [4, 64].
void ValidateLiggghtsCycle(const Scene& scene, int staves);

/// The deck text from the probe's meshes on: the meshes placed with the cone point at ${z_start}
/// (defined before: above the surface for the IP, at ip.depth for wished in place), the IP to
/// ip.depth at ip.velocity (forces.txt as for --stage ip) or the probe wished in place (the grains
/// it overlaps deleted, the bed settled around it), the peak test, the six stages, cycle.txt, the
/// cone's mesh at the end (cone_end<step>.stl); the cost probe. Expects the variables `surface`,
/// `z_start` and `cycle_probe_chunks` and the physics defined.
LiggghtsCycleDeck LiggghtsCycleText(const Scene& scene, const LiggghtsCycleInput& in);

}  // namespace burrow::dem
