#include "dem_reference/model.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace burrow::dem {
namespace {

[[noreturn]] void Bad(const std::string& field, double v, const char* unit, const char* rule) {
  throw InputError("dem." + field + " = " + FormatValue(v) + unit + ": " + rule);
}

}  // namespace

void ValidateDemSpec(const DemSpec& s) {
  ValidateMaterial(s.grain, "dem.grain");
  ValidateMaterial(s.wall, "dem.wall");
  ValidateMaterial(s.probe, "dem.probe");
  if (!(s.r_min > 0.0) || !std::isfinite(s.r_min)) Bad("r_min", s.r_min, " m", "must be > 0");
  if (!(s.r_max >= s.r_min) || !std::isfinite(s.r_max)) Bad("r_max", s.r_max, " m", "must be >= r_min");
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(s.gravity[k])) Bad("gravity[" + std::to_string(k) + "]", s.gravity[k], " m/s2", "must be finite");
  if (!(s.time_step_safety > 0.0 && s.time_step_safety <= 1.0))
    Bad("time_step_safety", s.time_step_safety, "", "must be in (0, 1]");
  if (!(s.skin_ratio > 0.0) || !std::isfinite(s.skin_ratio)) Bad("skin_ratio", s.skin_ratio, "", "must be > 0");
  if (!(s.max_overlap_ratio > 0.0 && s.max_overlap_ratio < 1.0))
    Bad("max_overlap_ratio", s.max_overlap_ratio, "", "must be in (0, 1)");
  if (!(s.freeze_distance >= 0.0) || !std::isfinite(s.freeze_distance))
    Bad("freeze_distance", s.freeze_distance, " m", "must be >= 0 (0: no freezing)");
  if (!(s.freeze_velocity >= 0.0) || !std::isfinite(s.freeze_velocity))
    Bad("freeze_velocity", s.freeze_velocity, " m/s", "must be >= 0");
  for (size_t w = 0; w < s.planes.size(); ++w) {
    const double* n = s.planes[w].normal;
    double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0.0) || !std::isfinite(len))
      Bad("planes[" + std::to_string(w) + "].normal length", len, "", "must be > 0 and finite");
  }
  for (size_t w = 0; w < s.cylinders.size(); ++w)
    if (!(s.cylinders[w].radius > 2.0 * s.r_max))
      Bad("cylinders[" + std::to_string(w) + "].radius", s.cylinders[w].radius, " m", "must be > 2 r_max");
}

DemModel BuildDemModel(const DemSpec& spec) {
  ValidateDemSpec(spec);
  DemModel m;
  m.spec = spec;
  for (PlaneWall& p : m.spec.planes) {
    double len = std::sqrt(p.normal[0] * p.normal[0] + p.normal[1] * p.normal[1] + p.normal[2] * p.normal[2]);
    for (double& c : p.normal) c /= len;
  }
  // R* and m* are per pair; a unit pair gives the shared E*, G*, beta, mu
  m.grain = ConstantsOf(MakeContactPair(spec.grain, 1.0, 1.0, spec.grain, 1.0, 1.0));
  m.wall = ConstantsOf(MakeWallPair(spec.grain, 1.0, 1.0, spec.wall));
  // the probe-soil friction is the probe's own (the study's mu_p), not a mixture with the grains'
  m.probe = ConstantsOf(MakeWallPair(spec.grain, 1.0, 1.0, spec.probe));
  m.probe.friction = spec.probe.friction;
  m.probe_tangential = m.probe.friction > 0.0;
  m.tangential = m.grain.friction > 0.0;
  m.wall_tangential = m.wall.friction > 0.0 && m.n_walls() > 0;
  m.rayleigh_time = RayleighTime(spec.grain, spec.r_min);
  m.dt = spec.time_step_safety * m.rayleigh_time;
  m.skin = spec.skin_ratio * spec.r_max;
  m.cell_size = 2.0 * spec.r_max + m.skin;
  return m;
}

}  // namespace burrow::dem
