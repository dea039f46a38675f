#include "dem_reference/liggghts_results.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "common/error.h"
#include "common/text.h"

namespace burrow::dem {

std::vector<LiggghtsForceSample> ParseLiggghtsForces(const std::string& text, int n_parts, const std::string& origin) {
  std::vector<LiggghtsForceSample> out;
  const size_t columns = 3 + 3 * size_t(n_parts);  // step, t, z_cone, fx fy fz per part
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool truncated = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (truncated)
      throw InputError(origin + " line " + std::to_string(line_no - 1) + ": a short row before the end of the file");
    std::istringstream row(t);
    std::vector<double> v;
    for (double x; row >> x;) v.push_back(x);
    if (!row.eof() || v.size() > columns)
      throw InputError(origin + " line " + std::to_string(line_no) + ": \"" + t + "\": expected " +
                       std::to_string(columns) + " numbers (step, t, z_cone, then fx fy fz of " +
                       std::to_string(n_parts) + " parts)");
    if (v.size() < columns) {  // the last row of a stopped run may be cut off
      truncated = true;
      continue;
    }
    LiggghtsForceSample s;
    s.step = std::int64_t(v[0]);
    s.t = v[1];
    s.z_cone = v[2];
    for (int p = 0; p < n_parts; ++p) s.force.push_back({v[3 + 3 * p], v[4 + 3 * p], v[5 + 3 * p]});
    out.push_back(s);
  }
  return out;
}

LiggghtsLog ParseLiggghtsLog(const std::string& text) {
  LiggghtsLog log;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("burrow: ", 0) == 0) {
      log.notes.push_back(line.substr(8));
      if (line.rfind("burrow: ip done", 0) == 0) log.ip_done = true;
    } else if (line.rfind("ERROR", 0) == 0) {
      log.errors.push_back(line);
    } else if (line.rfind("Loop time of ", 0) == 0) {
      double loop = 0.0;
      int procs = 0, atoms = 0;
      long long steps = 0;
      if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps with %d atoms", &loop, &procs, &steps,
                      &atoms) == 4) {
        log.loop_time += loop;
        log.steps += steps;
        log.ranks = procs;
        log.atoms = atoms;
      }
    }
  }
  return log;
}

LiggghtsIp LiggghtsIpFromSamples(const std::vector<LiggghtsForceSample>& samples, const std::vector<std::string>& parts,
                                 double surface, double velocity, double dt, int output_every) {
  LiggghtsIp ip;
  ip.work.assign(parts.size(), 0.0);
  const auto shaft = std::find(parts.begin(), parts.end(), std::string("shaft")) - parts.begin();
  for (const auto& s : samples) {
    double QT = 0.0, QS = 0.0;
    for (size_t p = 0; p < parts.size(); ++p) {
      (std::ptrdiff_t(p) == shaft ? QS : QT) += s.force[p][2];
      // each row is the mean over output_every steps: its work over them is mean fz x v x (steps dt)
      ip.work[p] += s.force[p][2] * velocity * output_every * dt;
    }
    ip.depth.push_back(surface - s.z_cone);
    ip.Q_T.push_back(QT);
    ip.Q_S.push_back(QS);
    ip.Q_S_max = std::max(ip.Q_S_max, QS);
  }
  if (!samples.empty()) {
    ip.depth_end = ip.depth.back();
    ip.Q_T_end = ip.Q_T.back();
  }
  for (double w : ip.work) ip.work_total += w;
  return ip;
}

}  // namespace burrow::dem
