// Reading a run of a deck written by liggghts_deck.h back into burrow's quantities: the per-part
// forces of fix ave/time (forces.txt) and what the LIGGGHTS log says (the deck's "burrow: ..."
// notes, errors, loop times). The initial penetration's force-depth curve and works follow from
// the samples and the deck's numbers (the probe moves at a prescribed speed).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/cycle.h"
#include "common/scene.h"

namespace burrow::dem {

/// One row of forces.txt: the averages over the out_every steps up to `step`.
struct LiggghtsForceSample {
  std::int64_t step = 0;
  double t = 0.0;       ///< [s] simulated time
  double z_cone = 0.0;  ///< [m] cone point height
  std::vector<std::array<double, 3>> force;  ///< [N] grains' force on each part (deck order)
};

/// Parses forces.txt for a deck with `n_parts` meshes; throws InputError naming `origin`, the line
/// and what was expected when a row is malformed (a truncated last row, cut off by a stopped run,
/// is dropped).
std::vector<LiggghtsForceSample> ParseLiggghtsForces(const std::string& text, int n_parts, const std::string& origin);

/// What a LIGGGHTS log says about the run.
struct LiggghtsLog {
  std::vector<std::string> notes;   ///< the deck's "burrow: ..." lines, without the prefix
  std::vector<std::string> errors;  ///< "ERROR ..." lines
  double loop_time = 0.0;           ///< [s] sum of the runs' loop times
  std::int64_t steps = 0;           ///< [steps] sum over the runs
  int ranks = 0;                    ///< MPI processes of the last run
  int atoms = 0;                    ///< atoms at the end of the last run
  bool ip_done = false;             ///< the deck reached "ip done"
};

LiggghtsLog ParseLiggghtsLog(const std::string& text);

/// The initial penetration from the samples: depths below `surface` [m], Q_T (every part but the
/// shaft, vertical) and Q_S (the shaft), works W = sum of fz v dt per part (the parts move down at
/// `velocity` [m/s]; power delivered to the grains fz v).
struct LiggghtsIp {
  std::vector<double> depth, Q_T, Q_S;  ///< [m], [N], [N] per sample
  double depth_end = 0.0;               ///< [m]
  double Q_T_end = 0.0, Q_S_max = 0.0;  ///< [N]
  std::vector<double> work;             ///< [J] per part
  double work_total = 0.0;              ///< [J]
};

LiggghtsIp LiggghtsIpFromSamples(const std::vector<LiggghtsForceSample>& samples, const std::vector<std::string>& parts,
                                 double surface, double velocity, double dt, int output_every);

/// The cycle as the deck's "burrow: ..." log lines report it (liggghts_cycle.h): the stage records
/// (MakeStageRecord from each "stage NAME end END ..." line and the one before), the works booked
/// by the deck, and the targets by cycle_rules.h from the deck's measured F_S,r,peak, Q_S,max and Q_T
/// at the end of TPO (the deck's own target values beside them).
struct LiggghtsCycle {
  double F_S_r_peak = 0.0, Q_S_max = 0.0, Q_T_end_TPO = 0.0;  ///< [N] as the deck measured them
  double F_S_r_target = 0.0, F_Tcyl_r_target = 0.0;           ///< [N] ShaftAnchorTarget, TipAnchorTarget
  double deck_F_S_r_target = 0.0, deck_F_Tcyl_r_target = 0.0; ///< [N] the deck's
  bool tip_target_reached = false;  ///< the deck reached TAE (a "tip target" line)
  std::vector<StageRecord> stages;
  Works work;           ///< [J] the run's works (the last stage line's)
  bool done = false;    ///< "cycle done"
  std::string stopped;  ///< the word of "cycle stopped WORD" (no_advance, anchor_slip, timeout, no_peak)
};

/// Reads the cycle from the log's notes; R_S, R_c [m] the anchors' radii, soil_friction [-] mu;
/// `cycle` gives target_fraction. Throws InputError naming the line when a stage line is malformed.
LiggghtsCycle LiggghtsCycleFromNotes(const std::vector<std::string>& notes, const CycleSpec& cycle, double R_S,
                                     double R_c, double soil_friction);

/// A finished LIGGGHTS run of a deck written by burrow export liggghts, as burrow's summary.
struct LiggghtsImport {
  nlohmann::json summary;  ///< the summary JSON (engine "liggghts", status, bed, ip, solver)
  std::string ip_csv;      ///< depth_m,Q_T_N,Q_S_N of the initial penetration ("" without one)
  std::string stage;       ///< the deck's stage ("bed", "ip" or "cycle")
  RunStatus status = RunStatus::Ok;  ///< Ok, LiggghtsError, ParticlesLost, NotSettled or Incomplete
  std::string message;     ///< why, for a status other than Ok
};

/// Reads DIR/deck.json, the LIGGGHTS log (`log_file`, "" for DIR/log.liggghts) and, for a deck with an
/// IP, DIR/forces.txt; a cycle deck's summary is burrow dem --stage cycle's (ToJson) with the IP's
/// details, or with the probe wished in place its `install` record (the grains the deck deleted are
/// not counted as lost). Throws InputError naming the file when one is missing or not what the deck
/// wrote; a run that failed is a status, not an exception.
LiggghtsImport ImportLiggghtsRun(const std::string& dir, const std::string& log_file);

}  // namespace burrow::dem
