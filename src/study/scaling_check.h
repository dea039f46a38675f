// How well the study's Table 2 scaling carries a ROM result from one gravity to another: the ROM
// is run at both gravities, each quantity of the paper's table is scaled from the source run by
// its Table 2 dimension and set against the run at the target gravity. The scaling is first order:
// it is exact only when the soil's stiffness and strength scale with gravity as Table 2 assumes
// (stress ~ N with a constant friction angle and a stiffness proportional to the stress), which a
// pressure-dependent shear modulus and a stress-dependent Bolton dilatancy do not.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/cycle.h"
#include "common/scene.h"

namespace burrow::study {

/// One quantity: its value at the source gravity, that value scaled to the target gravity, and the
/// value of the run at the target gravity.
struct ScalingCheckRow {
  std::string name;      ///< observable name (calibration/quantities.h), e.g. "advance_per_cycle"
  std::string label;     ///< its label, e.g. "advance per cycle"
  std::string unit;      ///< "N", "m", "m/s", "s", "J", "-", "cm/J"
  double exponent = 0;   ///< Table 2 exponent a in X_to = X_from (N_to / N_from)^a
  double at_from = 0;    ///< [unit] run at N_from
  double scaled = 0;     ///< [unit] at_from scaled to N_to
  double direct = 0;     ///< [unit] run at N_to
  double difference = 0; ///< [unit] direct - scaled
  double relative = 0;   ///< [-] (direct - scaled) / |direct|; NaN when direct is 0
};

struct ScalingCheck {
  double N_from = 1, N_to = 1;       ///< [-] gravity multiples
  RunStatus status_from{}, status_to{};
  std::string message_from, message_to;
  /// the numeric, dimensioned quantities of the paper's table that both runs produce, table order
  std::vector<ScalingCheckRow> rows;
};

/// Runs the ROM on `base` at gravities N_from and N_to (the scene's gravity replaced) and compares
/// the Table 2 scaling of the first run with the second. Throws InputError for a gravity out of
/// range.
ScalingCheck CheckScaling(const Scene& base, double N_from, double N_to);

/// {"N_from", "N_to", "status_from", "status_to", "rows": [{name, unit, at_from, scaled, direct,
/// difference, relative}, ...]}
nlohmann::json ToJson(const ScalingCheck& check);

}  // namespace burrow::study
