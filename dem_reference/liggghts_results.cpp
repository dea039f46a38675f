#include "dem_reference/liggghts_results.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <filesystem>
#include <cstdio>
#include <sstream>

#include "common/cycle_rules.h"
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

namespace {

// "key value key value ..." (values numbers) into `out`; false when a value is not a number
bool KeyValues(const std::string& text, std::map<std::string, double>& out) {
  std::istringstream in(text);
  std::string key, value;
  while (in >> key >> value) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0') return false;
    out[key] = v;
  }
  return true;
}

double Need(const std::map<std::string, double>& kv, const std::string& key, const std::string& line) {
  auto it = kv.find(key);
  if (it == kv.end()) throw InputError("LIGGGHTS log: \"burrow: " + line + "\" has no " + key);
  return it->second;
}

}  // namespace

LiggghtsCycle LiggghtsCycleFromNotes(const std::vector<std::string>& notes, const CycleSpec& cycle, double R_S,
                                     double R_c, double soil_friction) {
  LiggghtsCycle c;
  StageSnapshot start;
  bool targets = false;
  for (const auto& n : notes) {
    std::map<std::string, double> kv;
    if (n.rfind("targets ", 0) == 0) {
      if (!KeyValues(n.substr(8), kv)) throw InputError("LIGGGHTS log: \"burrow: " + n + "\": not key-value numbers");
      c.F_S_r_peak = Need(kv, "F_S_r_peak", n);
      c.deck_F_S_r_target = Need(kv, "F_S_r_target", n);
      c.Q_S_max = Need(kv, "Q_S_max", n);
      targets = true;
    } else if (n.rfind("tip target ", 0) == 0) {
      if (!KeyValues(n.substr(11), kv)) throw InputError("LIGGGHTS log: \"burrow: " + n + "\": not key-value numbers");
      c.deck_F_Tcyl_r_target = Need(kv, "F_Tcyl_r_target", n);
      c.Q_T_end_TPO = Need(kv, "Q_T_end", n);
      c.tip_target_reached = true;
    } else if (n.rfind("stage ", 0) == 0 && n.find(" end ") != std::string::npos) {
      // "stage NAME end END key value ..."
      std::istringstream in(n);
      std::string word, name, end_word, end;
      in >> word >> name >> end_word >> end;
      std::string rest;
      std::getline(in, rest);
      if (!KeyValues(rest, kv)) throw InputError("LIGGGHTS log: \"burrow: " + n + "\": not key-value numbers");
      int stage = -1;
      for (int k = 0; k < kStageCount; ++k)
        if (name == StageName(Stage(k))) stage = k;
      const auto e = StageEndFromName(end);
      if (stage < 0 || !e) throw InputError("LIGGGHTS log: \"burrow: " + n + "\": unknown stage or end");
      const StageSnapshot now{Need(kv, "t", n), Need(kv, "u_S", n), Need(kv, "u_T", n), Need(kv, "W_tot", n)};
      const StageLoads loads{Need(kv, "F_S_r", n), Need(kv, "F_Tcyl_r", n), Need(kv, "Q_T", n)};
      c.stages.push_back(MakeStageRecord(Stage(stage), 1, *e, start, now, loads, Need(kv, "tip_advance", n),
                                         Need(kv, "shaft_advance", n), R_S, R_c));
      c.work.W_SE = Need(kv, "W_SE", n), c.work.W_TP = Need(kv, "W_TP", n), c.work.W_TO = Need(kv, "W_TO", n);
      c.work.W_TAE = Need(kv, "W_TAE", n), c.work.W_SC = Need(kv, "W_SC", n), c.work.W_SR = Need(kv, "W_SR", n);
      c.work.W_TAC = Need(kv, "W_TAC", n);
      start = now;
    } else if (n.rfind("cycle done", 0) == 0) {
      c.done = true;
    } else if (n.rfind("cycle stopped ", 0) == 0) {
      std::istringstream in(n.substr(14));
      in >> c.stopped;
    }
  }
  // the targets by cycle_rules.h from the deck's measured inputs (the deck's own are reported beside)
  if (targets) c.F_S_r_target = ShaftAnchorTarget(cycle, c.F_S_r_peak);
  if (c.tip_target_reached) c.F_Tcyl_r_target = TipAnchorTarget(c.Q_S_max, c.Q_T_end_TPO, soil_friction);
  return c;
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
  const bool wip = stage == "cycle" && m.at("cycle").value("ip_install", "ip") == "wished_in_place";
  // wished in place: the deck's notes on the installation (the grains it deleted leave the count)
  struct {
    bool placed = false, settled = false;
    double surface = -1.0, cone_point = 0.0, ke_ratio = 0.0;
    int removed = 0, before = 0;
    long long steps = 0;
  } w;
  if (wip)
    for (const auto& n : log.notes) {
      if (std::sscanf(n.c_str(), "wished in place at step %*d: surface %lf m, cone point %lf m", &w.surface,
                      &w.cone_point) == 2)
        w.placed = true;
      std::sscanf(n.c_str(), "wished in place: removed %d of %d grains", &w.removed, &w.before);
      if (std::sscanf(n.c_str(), "wished in place settled after %lld steps: E_kin ratio %lf", &w.steps, &w.ke_ratio) == 2)
        w.settled = true;
      std::sscanf(n.c_str(), "wished in place not settled: E_kin ratio %lf after %lld steps", &w.ke_ratio, &w.steps);
    }
  const int particles = int(m.at("particles")) - w.removed;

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
  LiggghtsIp ip_result;
  if (wip) {
    if (!w.placed) throw InputError(log_path + ": no \"burrow: wished in place at step\" line (the deck stopped before it)");
    ip_result.depth_end = w.surface - w.cone_point;
    summary["ip"] = {{"depth", ip_result.depth_end}, {"Q_T_end", 0.0}, {"Q_S_max", 0.0}, {"surface_height", w.surface},
                     {"steps", 0}};
    summary["install"] = {{"method", "wished_in_place"}, {"removed_grains", w.removed}, {"grains_before", w.before},
                          {"settle_steps", w.steps}, {"ke_ratio", w.ke_ratio}, {"settled", w.settled},
                          {"source", "liggghts"}};
  } else if (stage == "ip" || stage == "cycle") {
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
    ip_result = ip;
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
  if (stage == "cycle") {
    // the stage table and works as burrow dem --stage cycle reports them (common/cycle.h ToJson)
    const auto& cm = m.at("cycle");
    CycleSpec spec;
    spec.target_fraction = cm.at("target_fraction");
    const double R_S = cm.at("shaft_radius"), R_c = cm.at("cone_radius"), mu = cm.at("soil_friction");
    const LiggghtsCycle c = LiggghtsCycleFromNotes(log.notes, spec, R_S, R_c, mu);
    RunSummary rs;
    rs.engine = "liggghts";
    rs.gravity.g = m.at("gravity").at("g");
    rs.gravity.N = m.at("gravity").at("N");
    rs.ip.depth = ip_result.depth_end;
    rs.ip.Q_T_end = ip_result.Q_T_end;
    rs.ip.Q_S_max = c.Q_S_max;
    rs.F_S_r_peak = c.F_S_r_peak;
    rs.F_S_r_target = c.F_S_r_target;
    rs.F_Tcyl_r_target = c.F_Tcyl_r_target;
    rs.stages = c.stages;
    rs.work = c.work;
    const double tip = c.stages.empty() ? 0.0 : c.stages.back().tip_advance;
    const double shaft = c.stages.empty() ? 0.0 : c.stages.back().shaft_advance;
    const bool through_tac = !c.stages.empty() && c.stages.back().stage == Stage::TAC;
    if (status == RunStatus::Ok) {
      if (c.stopped == "no_advance") fail(RunStatus::NoAdvance, "the shaft anchor could not push the tip (C3 at the start of TPO)");
      else if (c.stopped == "anchor_slip") fail(RunStatus::AnchorSlip, "the tip anchor's capacity fell below the shaft resistance (C9) in SR");
      else if (c.stopped == "timeout")
        fail(RunStatus::Timeout, std::string(c.stages.empty() ? "a stage" : StageName(c.stages.back().stage)) +
                                     " did not end within dem.max_stage_time");
      else if (!c.stopped.empty()) fail(RunStatus::Incomplete, "the deck stopped the cycle: " + c.stopped);
      else if (!c.done || !through_tac)
        fail(RunStatus::Incomplete, "the cycle did not finish (" + std::to_string(c.stages.size()) +
                                        " stages in the log, no \"cycle done\")");
    }
    rs.status = status;
    rs.message = message;
    rs.cycles_completed = status == RunStatus::Ok && through_tac ? 1 : 0;
    rs.advance_per_cycle = rs.cycles_completed ? shaft : 0.0;
    rs.depth_reached = ip_result.depth_end + tip;
    rs.energy_per_m = shaft > 0 ? rs.work.total() / shaft : 0.0;
    nlohmann::json j = ToJson(rs);
    // the IP's and the run's details as for --stage ip
    for (const auto& [k, v] : summary["ip"].items())
      if (!j["ip"].contains(k)) j["ip"][k] = v;
    j["bed"] = summary["bed"];
    if (wip) j["install"] = summary["install"];
    j["solver"] = {{"wall_time_s", log.loop_time}, {"ranks", log.ranks}, {"steps", log.steps},
                   {"particles", log.atoms}, {"log", log_path}};
    j["cycle_deck"] = {{"F_S_r_target", c.deck_F_S_r_target},
                       {"F_Tcyl_r_target", c.deck_F_Tcyl_r_target},
                       {"Q_T_end_TPO", c.Q_T_end_TPO},
                       {"staves", cm.at("staves")},
                       {"chunk_steps", cm.at("chunk_steps")},
                       {"cycle_file", "cycle.txt"}};
    out.summary = std::move(j);
    out.status = status;
    out.message = message;
    return out;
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
