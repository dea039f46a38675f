#include "dem_reference/probe_run.h"

#include "common/error.h"

namespace burrow::dem {

KinematicProbe::KinematicProbe(const ProbeDimensions& dims, const ProbePose& pose0, const ProbeRates& rates,
                               double t0)
    : dims_(dims), pose_ref_(pose0), pose_(pose0), rates_(rates), t_ref_(t0), t_(t0) {
  parts_ = MakeProbeParts(dims_, pose_, rates_);  // validates
  work_.assign(parts_.size(), 0.0);
}

ProbePose KinematicProbe::PoseAt(double t) const {
  double dt = t - t_ref_;
  ProbePose p = pose_ref_;
  p.z_cone_point += rates_.v_cone * dt;
  p.z_shaft_bottom += rates_.v_shaft * dt;
  p.u_S += rates_.v_S * dt;
  p.u_T += rates_.v_T * dt;
  p.x_cone += rates_.v_x * dt;
  return p;
}

const std::vector<ProbePart>& KinematicProbe::PartsAt(double t) {
  t_ = t;
  pose_ = PoseAt(t);
  std::vector<ProbePart> parts = MakeProbeParts(dims_, pose_, rates_);
  // the slots stay fixed: a neck appearing or vanishing would shift them (and their histories)
  BURROW_ASSERT(parts.size() == parts_.size(), "KinematicProbe: the set of parts changed (neck length crossed 0)");
  parts_ = std::move(parts);
  return parts_;
}

bool KinematicProbe::Loads(double t, double dt, const std::vector<PartLoad>& loads) {
  last_ = loads;
  for (size_t p = 0; p < loads.size() && p < work_.size(); ++p) work_[p] += loads[p].power * dt;
  ++steps_;
  if (record_every_ > 0 && (steps_ - 1) % record_every_ == 0) samples_.push_back(ProbeSample{t, pose_, loads});
  return pose_.z_cone_point > stop_z_;
}

void KinematicProbe::SetRates(const ProbeRates& rates) {
  pose_ref_ = PoseAt(t_);
  t_ref_ = t_;
  rates_ = rates;
}

}  // namespace burrow::dem
