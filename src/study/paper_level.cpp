// The model's values at one gravity level of the paper comparison (see paper_level.h).
#include "study/paper_level.h"

#include <cmath>

#include "calibration/quantities.h"
#include "common/error.h"
#include "common/output.h"

namespace burrow::study {

const StageRecord* PaperLevel::StageOf(Stage s) const { return calibration::FirstStage(run, s); }

std::optional<double> ModelNumber(const PaperLevel& L, const std::string& key, std::string* why) {
  const RunSummary& r = L.run;
  std::optional<double> v = calibration::ObservableNamed(key).Value(r);
  if (!v) {
    // why it does not exist, the most basic reason first
    double W = r.work.total();
    if (r.cycles_completed < 1)
      *why = "no cycle completed (status " + std::string(RunStatusName(r.status)) + (r.message.empty() ? "" : ": " + r.message) + ")";
    else if (W > 0)
      *why = key + ": the run did not reach the stage that gives it (status " + RunStatusName(r.status) + ")";
    else
      *why = "W_tot = " + FormatValue(W) + " J is not positive";
    return std::nullopt;
  }
  if (!std::isfinite(*v)) {
    *why = key + " = " + FormatValue(*v) + " is not finite";
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> ModelLabel(const PaperLevel& L, const std::string& key, std::string* why) {
  auto c = calibration::ObservableNamed(key).Category(L.run);
  if (!c) *why = key + ": stage not reached (status " + RunStatusName(L.run.status) + ")";
  return c;
}

}  // namespace burrow::study
