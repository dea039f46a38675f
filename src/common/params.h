// The one parameter table: name, unit, default, bounds and doc of every scene field. It drives
// scene parsing and validation, the resolved-input listing, scene output, --set overrides and
// (later) the calibration's bounds. There is no second, hand-kept list.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/scene.h"

namespace burrow {

/// RealList: a TOML array of numbers (e.g. the DEM's PRM zone radii); each element is checked
/// against [lower, upper]; the default is default_text in TOML syntax ("[0.2, 1]").
enum class ParamKind { Real, Integer, Choice, Text, RealList };

struct ParamDef {
  std::string key;   ///< dotted TOML path, e.g. "probe.shaft_diameter"
  ParamKind kind;
  std::string unit;  ///< unit in the scene file: "m", "deg", "Pa", "-", ...
  double to_si;      ///< scene value * to_si = value stored in Scene (SI, radians)
  double default_value;  ///< in scene-file units; NaN for a member of a one-of group without default
  double lower, upper;   ///< allowed range in scene-file units
  bool lower_open, upper_open;  ///< exclusive bounds
  std::vector<std::string> choices;  ///< Choice: allowed words
  std::string default_text;          ///< Choice/Text default ("" for none)
  std::string group;  ///< one-of group ("gravity", "density"): at most one member may be given
  std::string doc;    ///< one line, with the paper's symbol
  double* (*real)(Scene&) = nullptr;
  int* (*integer)(Scene&) = nullptr;
  std::string* (*text)(Scene&) = nullptr;
  std::vector<double>* (*list)(Scene&) = nullptr;  ///< RealList: values * to_si

  bool HasDefault() const {
    return (kind == ParamKind::Real || kind == ParamKind::Integer) ? !std::isnan(default_value)
                                                                   : !default_text.empty();
  }
  /// "> 0", "in [0, 1)", ...: the constraint as printed in messages and docs.
  std::string RangeText() const;
  /// Checks a scene-file value; throws InputError "key = value unit (where): must be ..." when out
  /// of range; `where` is e.g. "line 3" or "--set" (may be empty).
  void Check(double value, const std::string& where = "") const;
};

/// The scene parameter table, in documentation order.
const std::vector<ParamDef>& SceneParams();

/// Looks a key up; nullptr when unknown.
const ParamDef* FindParam(const std::string& key);

/// Every key, for "did you mean" suggestions.
std::vector<std::string> SceneParamKeys();

}  // namespace burrow
