#include "calibration/quantities.h"

#include <algorithm>
#include <cmath>

namespace burrow::calibration {
namespace {

const StageRecord* FirstStage(const RunSummary& r, Stage s) {
  for (const auto& st : r.stages)
    if (st.stage == s && st.cycle == 1) return &st;
  return nullptr;
}

}  // namespace

const std::vector<std::string>& KnownQuantities() {
  static const std::vector<std::string> q = {
      "F_S_r_target", "ER_S_after_SE", "v_S_r_mean_SE", "tpo_advance", "ER_S_after_TPO", "v_S_r_mean_TPO",
      "tpo_duration", "W_tot", "W_TO_share", "W_SE_share", "W_TO_plus_W_SE_share", "advance_per_cycle",
      "ER_T_after_TAE", "ER_T_increase_TAE", "ER_T_increase_SC", "ip_depth", "tpo_end", "se_end", "tae_end"};
  return q;
}

std::optional<double> ModelValue(const RunSummary& r, const std::string& q) {
  const StageRecord* se = FirstStage(r, Stage::SE);
  const StageRecord* tpo = FirstStage(r, Stage::TPO);
  const StageRecord* tae = FirstStage(r, Stage::TAE);
  const StageRecord* sc = FirstStage(r, Stage::SC);
  double W = r.work.total();
  if (q == "F_S_r_target") return r.F_S_r_target;
  if (q == "ip_depth") return r.ip.depth;
  if (q == "ER_S_after_SE" && se) return se->ER_S_end;
  if (q == "v_S_r_mean_SE" && se) return se->v_S_r_mean;
  if (q == "tpo_advance" && tpo) return tpo->tip_advance;
  if (q == "ER_S_after_TPO" && tpo) return tpo->ER_S_end;
  if (q == "v_S_r_mean_TPO" && tpo) return tpo->v_S_r_mean;
  if (q == "tpo_duration" && tpo) return tpo->t_end - tpo->t_start;
  if (q == "ER_T_after_TAE" && tae) return tae->ER_T_end;
  if (q == "ER_T_increase_TAE" && tae) return tae->ER_T_end;
  if (q == "ER_T_increase_SC" && tae && sc) return sc->ER_T_end - tae->ER_T_end;
  if (r.cycles_completed >= 1) {
    if (q == "W_tot") return W;
    if (q == "W_TO_share" && W > 0) return r.work.W_TO / W;
    if (q == "W_SE_share" && W > 0) return r.work.W_SE / W;
    if (q == "W_TO_plus_W_SE_share" && W > 0) return (r.work.W_TO + r.work.W_SE) / W;
    if (q == "advance_per_cycle") return r.advance_per_cycle;
  }
  return std::nullopt;
}

std::optional<std::string> ModelCategory(const RunSummary& r, const std::string& q) {
  Stage s = q == "se_end" ? Stage::SE : q == "tpo_end" ? Stage::TPO : Stage::TAE;
  if (q != "se_end" && q != "tpo_end" && q != "tae_end") return std::nullopt;
  const StageRecord* st = FirstStage(r, s);
  if (!st) return std::nullopt;
  return std::string(StageEndName(st->end));
}

double CategoryMargin(const RunSummary& r, const Scene& scene, const std::string& q, const std::string& expected) {
  auto got = ModelCategory(r, q);
  if (!got) return 1.0;
  if (*got == expected) return 0.0;
  const CycleSpec& cy = scene.cycle;
  if (q == "tpo_end") {
    const StageRecord* tpo = FirstStage(r, Stage::TPO);
    if (expected == "C4") return std::clamp(1.0 - tpo->tip_advance / (cy.advance_max * scene.probe.cone_diameter), 0.0, 1.0);
    if (expected == "C2") return std::clamp(1.0 - tpo->ER_S_end / cy.ER_S_max, 0.0, 1.0);
  }
  if (q == "se_end" && expected == "C1") {
    const StageRecord* se = FirstStage(r, Stage::SE);
    return std::clamp(se->ER_S_end / cy.ER_S_max, 0.0, 1.0);
  }
  return 1.0;
}

std::string QuantityUnit(const std::string& q) {
  if (q == "F_S_r_target") return "N";
  if (q == "v_S_r_mean_SE" || q == "v_S_r_mean_TPO") return "m/s";
  if (q == "tpo_advance" || q == "advance_per_cycle" || q == "ip_depth") return "m";
  if (q == "tpo_duration") return "s";
  if (q == "W_tot") return "J";
  if (q == "tpo_end" || q == "se_end" || q == "tae_end") return "";
  return "-";
}

nlohmann::json DatasetFromSummaries(const std::vector<RunSummary>& runs, const std::vector<std::string>& sources) {
  nlohmann::json obs = nlohmann::json::array();
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunSummary& r = runs[i];
    double N = r.gravity.N;
    char tag[64];
    std::snprintf(tag, sizeof tag, "@N=%.6g#%zu", N, i);
    for (const auto& q : KnownQuantities()) {
      nlohmann::json o = {{"id", q + tag}, {"quantity", q}, {"N", N}, {"unit", QuantityUnit(q)},
                          {"source", r.engine + " summary " + sources[i]}};
      if (auto c = ModelCategory(r, q)) {
        o["category"] = *c;
      } else if (auto v = ModelValue(r, q); v && std::isfinite(*v)) {
        o["value"] = *v;
      } else {
        continue;
      }
      obs.push_back(o);
    }
  }
  return {{"name", "summaries"},
          {"citation", "reference results from run summaries (" + std::to_string(runs.size()) + " files)"},
          {"description", "made by burrow dataset from burrow run/dem/paper summary JSON files"},
          {"units", "SI"},
          {"observations", obs}};
}

}  // namespace burrow::calibration
