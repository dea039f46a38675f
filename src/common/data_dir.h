// Where the tool's shipped files are: the study's scenes (scenes/), the dataset (data/wang2024.json)
// and the calibrated parameter files (data/calibrated/). The same layout serves an installed tool
// (PREFIX/share/burrow/{data,scenes}, next to PREFIX/bin/burrow) and a build-tree binary (the
// checkout it was built from), so that commands find their defaults from any working directory.
#pragma once

#include <string>

namespace burrow {

/// How the data folder was found.
enum class DataOrigin {
  Environment,  ///< the BURROW_DATA_DIR environment variable (names the data/ folder)
  Installed,    ///< ../share/burrow next to the running executable (cmake --install)
  Checkout,     ///< the source tree the binary was built from
  WorkingDir,   ///< none of these: ./data relative to the working directory
};

struct DataLocation {
  std::string root;   ///< the folder holding data/ and scenes/
  std::string data;   ///< root + "/data" (or BURROW_DATA_DIR)
  DataOrigin origin = DataOrigin::WorkingDir;
};

/// Finds the shipped files, first match wins: BURROW_DATA_DIR (non-empty), then
/// <dir of /proc/self/exe>/../share/burrow when it holds data/wang2024.json, then the checkout
/// the binary was built from (when it still holds data/wang2024.json), else "data" (the working
/// directory). Paths are absolute except in the last case.
DataLocation FindData();

/// In words, for a report line: "installed data in /opt/burrow/share/burrow", "the checkout
/// /src/burrow", "BURROW_DATA_DIR=/x/data", "./data (working directory)".
std::string DataOriginText(const DataLocation& where);

/// The study's scene, <root>/scenes/paper.toml.
std::string ShippedSceneFile();
/// The study's calibrated parameters, <data>/calibrated/wang2024.toml, or "" when it is missing.
std::string ShippedParamsFile();
/// The calibration behind them, <root>/calibration/paper.toml, or "" when it is missing.
std::string ShippedCalibrationFile();

}  // namespace burrow
