// The ROM against DEM results, side by side (burrow bench --against-dem; issue 9).
#pragma once

#include <string>
#include <vector>

namespace burrow::cli {

struct DemComparison {
  std::string csv;       ///< run,N,quantity,unit,dem,rom,rel_error,rom_time_s,dem_time_s,speedup
  std::string markdown;  ///< one table per run
};

/// Runs the ROM on each DEM result folder's resolved scene (scene.toml, with `params` files and
/// `sets` overrides applied) `repeats` times and compares it with the folder's summary.json.
/// Throws InputError naming the folder when it lacks either file or is not a DEM summary.
DemComparison CompareWithDem(const std::vector<std::string>& dirs, const std::vector<std::string>& params,
                             const std::vector<std::string>& sets, int repeats);

/// One point of the work-precision study across engines: a DEM result or a ROM variant, its run
/// time and its errors against the reference DEM run.
struct EnginePoint {
  std::string label;   ///< the DEM folder's name, or "ROM <params> rtol <r>"
  std::string engine;  ///< "dem" or "rom"
  std::string status;  ///< the run's status ("ok", or why it stopped)
  std::string ends;    ///< the first cycle's stage end criteria in order ("C1 C4 C5 C7 C8 C10")
  double time_s = 0.0; ///< [s] DEM: the probe's stages (peak test, cycle) without bed and installation; ROM: median
  std::vector<double> errors;  ///< [-] |relative error| per WorkPrecisionQuantities() entry; NaN: not available
  double error_forces = 0.0;   ///< [-] the largest force error (F_S,r,target, F_Tcyl,r,target)
  double error_works = 0.0;    ///< [-] |W_SE error|
  double error_max = 0.0;      ///< [-] the largest of all
  bool usable = false;         ///< every quantity there and no numerical failure
  bool pareto = false;         ///< on the front: no other usable point is faster and as accurate
};

struct WorkPrecision {
  std::vector<EnginePoint> points;
  std::string csv;       ///< one line per point
  std::string pareto_csv;  ///< the front, by time
  std::string markdown;
};

/// The quantities whose errors the study takes (names as in the comparison table).
const std::vector<std::string>& WorkPrecisionQuantities();

/// The work-precision study across engines (burrow bench --against-dem DIR... --reference REF):
/// each DEM folder and the ROM (the reference's scene with its defaults, and with each `variants`
/// parameter file) at rtol 1e-3, 1e-5 (the default) and 1e-7 against the DEM folder `reference`.
/// The reference must have reached TAE; a run without every quantity of the set, or stopped by a
/// numerical failure, is listed with its status and left off the front.
WorkPrecision WorkPrecisionAcrossEngines(const std::string& reference, const std::vector<std::string>& dem_dirs,
                                         const std::vector<std::string>& variants, int repeats);

/// Writes DIR/engines_work_precision.md, .csv, engines_pareto.csv and the log-log figure
/// engines_work_precision.png / .svg (a warning, not a failure, without gnuplot).
void WriteWorkPrecision(const std::string& dir, const WorkPrecision& wp, const std::string& reference);

}  // namespace burrow::cli
