// Probe drivers for the step loop (engine.h ProbeDriver): the probe's pose moves with prescribed
// rates (kinematic control), and every part's load is recorded and its work integrated.
// Force control (servo) and the cycle's stage machine build on this (issue 8).
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "dem_reference/engine.h"

namespace burrow::dem {

/// One recorded sample of the probe: pose and the parts' loads.
struct ProbeSample {
  double t = 0.0;  ///< [s]
  ProbePose pose;
  std::vector<PartLoad> loads;  ///< per part, in MakeProbeParts order
};

/// Prescribed velocities: pose(t) = pose0 + rates (t - t0). Works W_p = sum of power dt [J].
class KinematicProbe : public ProbeDriver {
 public:
  KinematicProbe(const ProbeDimensions& dims, const ProbePose& pose0, const ProbeRates& rates, double t0);

  const std::vector<ProbePart>& PartsAt(double t) override;
  bool Loads(double t, double dt, const std::vector<PartLoad>& loads) override;

  /// changes the rates from the current time on (the pose stays continuous)
  void SetRates(const ProbeRates& rates);
  /// records a sample every `every` steps (0: none)
  void RecordEvery(int every) { record_every_ = every; }
  /// stops the run once the cone point is at or below this height [m]
  void StopAtConeHeight(double z) { stop_z_ = z; }

  const ProbePose& pose() const { return pose_; }
  const std::vector<ProbePart>& parts() const { return parts_; }
  const std::vector<PartLoad>& last_loads() const { return last_; }
  const std::vector<double>& work() const { return work_; }  ///< [J] per part
  const std::vector<ProbeSample>& samples() const { return samples_; }

 private:
  ProbePose PoseAt(double t) const;

  ProbeDimensions dims_;
  ProbePose pose_ref_, pose_;
  ProbeRates rates_;
  double t_ref_ = 0.0, t_ = 0.0;
  std::vector<ProbePart> parts_;
  std::vector<PartLoad> last_;
  std::vector<double> work_;
  std::vector<ProbeSample> samples_;
  int record_every_ = 0;
  long steps_ = 0;
  double stop_z_ = -INFINITY;
};

}  // namespace burrow::dem
