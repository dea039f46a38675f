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

}  // namespace burrow::cli
