#include "study/scaling_check.h"

#include <cmath>

#include "calibration/quantities.h"
#include "common/gravity.h"
#include "common/scaling.h"
#include "rom/cycle.h"

namespace burrow::study {

ScalingCheck CheckScaling(const Scene& base, double N_from, double N_to) {
  Scene from = base, to = base;
  from.gravity = GravityFromN(N_from, "--from");
  to.gravity = GravityFromN(N_to, "--to");
  ValidateScene(from);
  ValidateScene(to);
  const RunSummary a = rom::RunCycles(from), b = rom::RunCycles(to);
  ScalingCheck c;
  c.N_from = from.gravity.N, c.N_to = to.gravity.N;
  c.status_from = a.status, c.status_to = b.status;
  c.message_from = a.message, c.message_to = b.message;
  for (const calibration::Observable* o : calibration::ObservablesFor(calibration::kUsePaper)) {
    if (o->is_category() || !o->dimension) continue;
    auto x = o->Value(a), y = o->Value(b);
    if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) continue;  // not produced by both runs
    ScalingCheckRow r;
    r.name = o->name, r.label = o->label, r.unit = o->unit;
    r.exponent = ScalingExponent(*o->dimension);
    r.at_from = *x;
    r.scaled = ScaleQuantity(*x, *o->dimension, c.N_from, c.N_to);
    r.direct = *y;
    r.difference = r.direct - r.scaled;
    r.relative = r.direct != 0 ? r.difference / std::abs(r.direct) : NAN;
    c.rows.push_back(r);
  }
  return c;
}

nlohmann::json ToJson(const ScalingCheck& c) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : c.rows)
    rows.push_back({{"name", r.name}, {"unit", r.unit}, {"exponent", r.exponent}, {"at_from", r.at_from},
                    {"scaled", r.scaled}, {"direct", r.direct}, {"difference", r.difference},
                    {"relative", num(r.relative)}});
  return {{"N_from", c.N_from},
          {"N_to", c.N_to},
          {"status_from", RunStatusName(c.status_from)},
          {"status_to", RunStatusName(c.status_to)},
          {"rows", rows}};
}

}  // namespace burrow::study
