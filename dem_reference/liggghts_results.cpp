#include "dem_reference/liggghts_results.h"

#include <algorithm>
#include <filesystem>
#include <cstdio>
#include <sstream>

#include "common/error.h"
#include "common/output.h"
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

namespace fs = std::filesystem;

LiggghtsImport ImportLiggghtsRun(const std::string& dir, const std::string& log_file) {
  LiggghtsImport out;
  const std::string manifest_path = dir + "/deck.json";
  if (!fs::exists(manifest_path))
    throw InputError(dir + ": no deck.json (not a folder written by burrow export liggghts)");
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(ReadTextFile(manifest_path, "deck manifest"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(manifest_path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (m.value("format", "") != "burrow liggghts deck" || m.value("version", 0) != 1)
    throw InputError(manifest_path + ": format/version is not \"burrow liggghts deck\" 1");
  const std::string log_path = log_file.empty() ? dir + "/log.liggghts" : log_file;
  if (!fs::exists(log_path))
    throw InputError(log_path + ": no LIGGGHTS log (run the deck with -log log.liggghts, or name the log with --log)");
  const LiggghtsLog log = ParseLiggghtsLog(ReadTextFile(log_path, "LIGGGHTS log"));
  const std::string stage = m.at("stage");
  out.stage = stage;
  const int particles = m.at("particles");

  RunStatus status = RunStatus::Ok;
  std::string message;
  auto fail = [&](RunStatus s, const std::string& why) {
    if (status == RunStatus::Ok) {
      status = s;
      message = why;
    }
  };
  if (!log.errors.empty()) fail(RunStatus::LiggghtsError, log.errors.front());
  if (log.atoms > 0 && log.atoms < particles)
    fail(RunStatus::ParticlesLost, std::to_string(particles - log.atoms) + " of " + std::to_string(particles) +
                               " grains left the box");
  for (const auto& n : log.notes)
    if (n.find("not settled") != std::string::npos) fail(RunStatus::NotSettled, n);

  nlohmann::json summary = {{"engine", "liggghts"},
                            {"gravity", m.at("gravity")},
                            {"status", "ok"},
                            {"stages", nlohmann::json::array()}};
  nlohmann::json notes = log.notes;
  summary["bed"] = {{"source", m.at("bed")}, {"particles", log.atoms}, {"notes", notes}};
  if (stage == "ip") {
    const std::string forces_path = dir + "/forces.txt";
    if (!fs::exists(forces_path))
      throw InputError(forces_path + ": not found (the deck writes it during the initial penetration)");
    std::vector<std::string> parts = m.at("parts");
    const auto samples = ParseLiggghtsForces(ReadTextFile(forces_path, "forces file"), int(parts.size()), forces_path);
    double surface = -1.0;
    if (m.at("surface").is_number()) surface = m.at("surface");
    for (const auto& n : log.notes)  // "ip starts at step S: surface X m, cone point Y m"
      if (double s, z; std::sscanf(n.c_str(), "ip starts at step %*d: surface %lf m, cone point %lf m", &s, &z) == 2)
        surface = s;
    if (surface < 0.0) throw InputError(log_path + ": no \"burrow: ip starts\" line with the surface height");
    const auto& ipm = m.at("ip");
    const double v = ipm.at("velocity"), depth = ipm.at("depth"), dt = m.at("dt");
    const int every = ipm.at("output_every");
    const LiggghtsIp ip = LiggghtsIpFromSamples(samples, parts, surface, v, dt, every);
    // the last window ends within one window's travel of the final depth
    const double window = v * every * dt;
    if (!log.ip_done || ip.depth_end < depth - 1.5 * window - 1e-12)
      fail(RunStatus::Incomplete, "the initial penetration reached " + FormatValue(ip.depth_end) + " m of " +
                             FormatValue(depth) + " m" + (log.ip_done ? "" : " (no \"ip done\" in the log)"));
    nlohmann::json works;
    for (size_t p = 0; p < parts.size(); ++p) works[parts[p]] = ip.work[p];
    summary["ip"] = {{"depth", ip.depth_end}, {"Q_T_end", ip.Q_T_end}, {"Q_S_max", ip.Q_S_max},
                     {"work", ip.work_total}, {"work_parts", works}, {"samples", samples.size()},
                     {"surface_height", surface}, {"steps", ipm.at("steps")}, {"output_every", every}};
    std::ostringstream c;
    c << "depth_m,Q_T_N,Q_S_N\n";
    for (size_t k = 0; k < ip.depth.size(); ++k)
      c << FormatValue(ip.depth[k]) << ',' << FormatValue(ip.Q_T[k]) << ',' << FormatValue(ip.Q_S[k]) << '\n';
    out.ip_csv = c.str();
  }
  summary["status"] = RunStatusName(status);
  if (!message.empty()) summary["message"] = message;
  summary["solver"] = {{"wall_time_s", log.loop_time}, {"ranks", log.ranks}, {"steps", log.steps},
                       {"particles", log.atoms}, {"log", log_path}};
  out.summary = std::move(summary);
  out.status = status;
  out.message = message;
  return out;
}

}  // namespace burrow::dem
