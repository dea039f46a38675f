// One gravity level of the paper comparison: its inputs, the ROM's run and the curves of the
// figures, and the model's value of each observable there (with the reason when there is none).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/cycle.h"
#include "common/scene.h"
#include "rom/cycle.h"
#include "rom/penetration.h"

namespace burrow::study {

struct PaperLevel {
  std::string label;  ///< the gravity as written on the command line: "1/6", "1", ...
  double N = 1.0;     ///< [-] g / 9.81 m/s2
  LoadedScene loaded; ///< the resolved scene at this gravity
  RunSummary run;     ///< the ROM's cycle
  std::vector<rom::PenetrationForces> ip;   ///< Figs. 5, 6: the IP curve
  std::vector<double> anchor_ER, anchor_F;  ///< Fig. 7: quasi-static shaft force [N] against ER_S after IP
  std::vector<CycleSample> tpo;        ///< Fig. 9: TPO samples of cycle 1
  std::string timeseries;                   ///< rows of timeseries.csv (no header)

  /// The first-cycle record of stage s, or nullptr.
  const StageRecord* StageOf(Stage s) const;
};

/// The model's number for observable `key` at one level; nullopt with the reason in *why when it
/// does not exist (stage not reached, no cycle completed, W_tot not positive, not finite).
std::optional<double> ModelNumber(const PaperLevel& level, const std::string& key, std::string* why);

/// The model's label for a category observable ("se_end", "tpo_end", "tae_end"); nullopt with the
/// reason in *why when its stage was not reached.
std::optional<std::string> ModelLabel(const PaperLevel& level, const std::string& key, std::string* why);

}  // namespace burrow::study
