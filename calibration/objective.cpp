#include "calibration/objective.h"

#include <cmath>
#include <limits>

#include "calibration/quantities.h"
#include "common/error.h"
#include "common/params.h"
#include "rom/cycle.h"

namespace burrow::calibration {

Objective::Objective(const Scene& base, const ParameterSpace& space, const Dataset& dataset,
                     const std::vector<Target>& targets, const std::vector<double>& gravities,
                     bool require_each_target, const GravitySettings& settings)
    : base_(base), space_(space), gravities_(gravities) {
  settings_.resize(gravities_.size());
  for (const auto& g : settings) {
    const ParamDef* def = FindParam(g.key);
    if (!def || !def->real)
      throw InputError("calibration gravity setting " + g.key + ": not a real-valued scene key (docs/scenes.md)");
    for (const auto& p : space_.params())
      if (p.def == def) throw InputError("calibration gravity setting " + g.key + ": it is a free parameter too");
    def->Check(g.value, "gravity setting at N = " + FormatValue(g.N));
    for (size_t gi = 0; gi < gravities_.size(); ++gi)
      if (std::abs(gravities_[gi] - g.N) <= 1e-9 * g.N) settings_[gi].push_back({def, g.value * def->to_si});
  }
  const auto& known = KnownQuantities();
  for (const auto& t : targets) {
    if (std::find(known.begin(), known.end(), t.quantity) == known.end())
      throw InputError("calibration target " + t.quantity + ": the model does not produce this quantity");
    if (!(t.sigma > 0.0) || !std::isfinite(t.sigma))
      throw InputError("calibration target " + t.quantity + ": sigma = " + FormatValue(t.sigma) + ": must be > 0");
    size_t found = 0;
    for (size_t gi = 0; gi < gravities_.size(); ++gi)
      for (const Observation* o : Find(dataset, t.quantity, gravities_[gi])) {
        observations_.push_back({o, t.sigma, gi});
        ++found;
      }
    if (found == 0 && require_each_target)
      throw InputError("calibration target " + t.quantity + ": no observation in the dataset at the chosen gravities");
  }
  runs_.resize(gravities_.size());
  scenes_.resize(gravities_.size());
}

Scene Objective::SceneAt(const std::vector<double>& u) const {
  Scene s = base_;
  std::vector<double> x = space_.ToPhysical(u);
  for (size_t i = 0; i < x.size(); ++i) *space_.params()[i].def->real(s) = x[i] * space_.params()[i].def->to_si;
  return s;
}

void Objective::RunAll(const std::vector<double>& u) {
  ++evaluations_;
  Scene s = SceneAt(u);
  std::string invalid;
  try {
    ValidateScene(s);
  } catch (const InputError& e) {
    invalid = e.what();
  }
  for (size_t gi = 0; gi < gravities_.size(); ++gi) {
    scenes_[gi] = s;
    scenes_[gi].gravity = GravityFromN(gravities_[gi]);
    for (const auto& [def, value] : settings_[gi]) *def->real(scenes_[gi]) = value;
  }
  long failed = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : failed)
  for (size_t gi = 0; gi < gravities_.size(); ++gi) {
    if (!invalid.empty()) {
      runs_[gi] = RunSummary{};
      runs_[gi].status = RunStatus::InvalidScene;
      runs_[gi].message = invalid;
    } else {
      runs_[gi] = rom::RunCycles(scenes_[gi]);
    }
    failed += runs_[gi].status != RunStatus::Ok;
  }
  failed_runs_ += failed;
}

std::vector<Residual> Objective::Residuals(const std::vector<double>& u) {
  RunAll(u);
  std::vector<Residual> out;
  for (const auto& o : observations_) {
    const RunSummary& run = runs_[o.gravity];
    double N = gravities_[o.gravity];
    Residual res;
    res.id = o.obs->id;
    res.quantity = o.obs->quantity;
    res.N = N;
    res.published = o.obs->PublishedText();
    res.model = std::numeric_limits<double>::quiet_NaN();
    bool failed = run.status != RunStatus::Ok;
    if (o.obs->kind == Observation::Kind::Category) {
      auto cat = ModelCategory(run, o.obs->quantity);
      if (cat) {
        Comparison c = Compare(*o.obs, *cat, N);
        res.model_text = *cat;
        res.rel_error = c.rel_error;
        res.within = c.within;
        res.r = CategoryMargin(run, scenes_[o.gravity], o.obs->quantity, o.obs->category) / o.sigma;
      } else {
        failed = true;
      }
    } else {
      auto m = ModelValue(run, o.obs->quantity);
      if (m && std::isfinite(*m)) {
        Comparison c = Compare(*o.obs, *m, N, WithinTolerance(*o.obs));
        res.model = *m;
        res.model_text = FormatValue(*m);
        res.rel_error = c.rel_error;
        res.within = c.within;
        double scale = o.obs->kind == Observation::Kind::Value ? std::abs(o.obs->value)
                       : std::isfinite(o.obs->lo) && std::isfinite(o.obs->hi)
                           ? 0.5 * std::abs(o.obs->lo + o.obs->hi)
                           : std::abs(std::isfinite(o.obs->lo) ? o.obs->lo : o.obs->hi);
        res.r = (*m - c.published) / (o.sigma * std::max(scale, 1e-300));
        if (AnchorNeverExpanded(o.obs->quantity, *m)) {  // a failed stage, not a bound held
          res.model_text += " (the anchor never expanded)";
          res.within = false;
          res.rel_error = 1.0;
          res.r = kFailedResidual / o.sigma;
        }
      } else {
        failed = true;
      }
    }
    if (failed && res.model_text.empty()) {
      res.model_text = std::string("failed: ") + RunStatusName(run.status);
      res.r = kFailedResidual / o.sigma;
      res.rel_error = std::numeric_limits<double>::infinity();
    } else if (run.status != RunStatus::Ok) {
      res.r = std::copysign(std::max(std::abs(res.r), kFailedResidual / o.sigma), res.r == 0 ? 1.0 : res.r);
    }
    out.push_back(res);
  }
  return out;
}

std::vector<double> Objective::ResidualVector(const std::vector<double>& u) {
  std::vector<double> r;
  for (const auto& res : Residuals(u)) r.push_back(res.r);
  return r;
}

double Objective::operator()(const std::vector<double>& u) {
  double J = 0.0;
  for (double r : ResidualVector(u)) J += r * r;
  return J;
}

}  // namespace burrow::calibration
