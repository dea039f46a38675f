// burrow sweep SWEEP --out DIR [--resume]: a design-space sweep of the ROM. Points run in
// parallel (OpenMP); each finished point is appended to DIR/points.csv at once (flushed), so a
// killed sweep resumes with --resume without redoing or losing any point; DIR/results.csv is the
// sorted table, DIR/manifest.json the inputs, DIR/summary.json the sweep's status. Failed points
// are rows with their status. Ctrl-C (SIGINT, SIGTERM) stops after the running points: the table
// of the finished ones is written, summary.json says "interrupted", and the exit status is 130.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <tuple>

#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/plot.h"
#include "common/error.h"
#include "common/output.h"
#include "common/scene.h"
#include "common/text.h"
#include "rom/cycle.h"
#include "rom/sweep.h"

namespace burrow::cli {
namespace {

std::string Header(const rom::SweepSpec& spec) {
  std::string h = "index,status";
  for (const auto& p : spec.parameters) h += "," + p.key;
  for (const auto& o : rom::SweepOutputNames()) h += "," + o;
  return h + ",message";
}

// rows already in points.csv (complete lines only); a torn last line is dropped
std::map<long, std::string> ReadDone(const std::string& file, const std::string& header) {
  std::map<long, std::string> done;
  std::ifstream in(file);
  if (!in) return done;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream lines(text);
  std::string line;
  bool first = true;
  size_t columns = std::count(header.begin(), header.end(), ',');
  while (std::getline(lines, line)) {
    if (first) {
      if (line != header) throw InputError("sweep --resume: " + file + " was written by a different sweep (header differs)");
      first = false;
      continue;
    }
    bool complete = !lines.eof() || (!text.empty() && text.back() == '\n');
    if (!complete || static_cast<size_t>(std::count(line.begin(), line.end(), ',')) != columns) continue;
    done[std::stol(line.substr(0, line.find(',')))] = line;
  }
  return done;
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  struct Args {
    std::string sweep, out = "out/sweep";
    bool resume = false, no_plots = false;
    long max_points = -1;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("sweep", "Design-space sweep of the ROM (grid, Latin hypercube, Sobol)");
  cmd->footer(
      "Example: burrow sweep scenes/sweep_gravity.toml --out out/sweep   (Ctrl-C, then --resume)\n"
      "The sweep file names the scene, parameter files, the design and the swept keys with bounds\n"
      "(docs/sweep.md). Progress goes to stderr.");
  cmd->add_option("SWEEP", a->sweep, "sweep file (TOML)")->required();
  cmd->add_option("--out", a->out, "output folder (default out/sweep)");
  cmd->add_flag("--resume", a->resume, "continue an interrupted sweep in the same folder");
  cmd->add_option("--max-points", a->max_points, "stop after this many new points (for tests and trials)");
  cmd->add_flag("--no-plots", a->no_plots, "do not render figures");
  cmd->callback([a]() {
    InterruptScope interrupt;  // one handler for the whole command
    const std::function<bool()> stop = interrupt.stop();
    rom::SweepSpec spec = rom::LoadSweepSpec(a->sweep);
    LoadedScene base = LoadSceneWithParams(spec.scene, spec.params_files);
    std::vector<std::vector<double>> design = rom::SweepDesign(spec);
    std::string header = Header(spec);
    std::string points_file = a->out + "/points.csv";
    if (!a->resume && std::filesystem::exists(points_file))
      throw InputError("sweep: " + points_file + " exists: use --resume to continue it, or another --out");
    EnsureDirectory(a->out);

    nlohmann::json manifest = {{"sweep", a->sweep}, {"scene", spec.scene}, {"params", spec.params_files},
                               {"design", spec.design}, {"seed", spec.seed}, {"points", design.size()}};
    nlohmann::json keys = nlohmann::json::array();
    for (const auto& p : spec.parameters) keys.push_back(p.key);
    manifest["keys"] = keys;
    manifest["inputs"] = design;
    if (a->resume && std::filesystem::exists(a->out + "/manifest.json")) {
      auto old = nlohmann::json::parse(ReadTextFile(a->out + "/manifest.json", "manifest"));
      if (old["inputs"] != manifest["inputs"])
        throw InputError("sweep --resume: the design differs from the one in " + a->out + "/manifest.json");
    }
    WriteFileAtomic(a->out + "/manifest.json", manifest.dump(1) + "\n");

    std::map<long, std::string> done = a->resume ? ReadDone(points_file, header) : std::map<long, std::string>{};
    // rewrite points.csv with the complete rows only, then append
    {
      std::string clean = header + "\n";
      for (const auto& [i, row] : done) clean += row + "\n";
      WriteFileAtomic(points_file, clean);
    }
    std::vector<long> pending;
    for (long i = 0; i < static_cast<long>(design.size()); ++i)
      if (!done.count(i)) pending.push_back(i);
    if (a->max_points >= 0 && static_cast<long>(pending.size()) > a->max_points) pending.resize(a->max_points);
    std::fprintf(stderr, "sweep: %zu points (%s), %zu done, %zu to run\n", design.size(), spec.design.c_str(),
                 done.size(), pending.size());

    std::ofstream out(points_file, std::ios::app);
    std::mutex mu;
    std::atomic<long> finished{0}, failed{0};
    auto t0 = std::chrono::steady_clock::now();
    double last = -1.0;
    std::atomic<bool> stopped{false};
#pragma omp parallel for schedule(dynamic, 1)
    for (size_t k = 0; k < pending.size(); ++k) {
      if (stopped || stop()) {  // the points not started yet are skipped
        stopped = true;
        continue;
      }
      long i = pending[k];
      std::string status, message;
      std::vector<std::string> outputs;
      try {
        Scene s = rom::SweepPointScene(base.scene, spec, design[i]);
        RunSummary r = rom::RunCycles(s);
        status = RunStatusName(r.status);
        message = r.message;
        outputs = rom::SweepOutputs(r);
      } catch (const std::exception& e) {
        status = "invalid_point";
        message = e.what();
        outputs.assign(rom::SweepOutputNames().size(), "");
      }
      // one CSV field: no separators or line breaks inside
      for (char& ch : message)
        if (ch == ',' || ch == '\n' || ch == '\r') ch = ';';
      std::string row = std::to_string(i) + "," + status;
      for (double v : design[i]) row += "," + FormatValue(v);
      for (const auto& o : outputs) row += "," + o;
      row += "," + message;
      std::lock_guard<std::mutex> lock(mu);
      out << row << '\n' << std::flush;
      done[i] = row;
      long n = ++finished;
      if (status != "ok") ++failed;
      double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (t - last >= 2.0 || n == static_cast<long>(pending.size())) {
        double rate = n / std::max(t, 1e-9);
        std::fprintf(stderr, "sweep: %ld/%zu points, %.0f points/min, %.0f s left, %ld failed\n", n, pending.size(),
                     60 * rate, (pending.size() - n) / std::max(rate, 1e-9), failed.load());
        last = t;
      }
    }
    out.close();
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // the sorted table of everything finished so far
    std::string sorted = header + "\n";
    for (const auto& [i, row] : done) sorted += row + "\n";
    WriteFileAtomic(a->out + "/results.csv", sorted);
    bool complete = done.size() == design.size();
    const bool interrupted = stopped && !complete;
    const char* status = complete ? "ok" : interrupted ? "interrupted" : "incomplete";
    long failed_all = 0;  // rows of every run so far whose status is not ok
    for (const auto& [i, row] : done) {
      const size_t c1 = row.find(',') + 1;
      if (row.compare(c1, row.find(',', c1) - c1, "ok") != 0) ++failed_all;
    }
    WriteFileAtomic(a->out + "/summary.json",
                    nlohmann::json{{"status", status},
                                   {"points", design.size()},
                                   {"done", done.size()},
                                   {"ran", finished.load()},
                                   {"failed", failed_all},
                                   {"wall_time_s", elapsed}}
                            .dump(2) +
                        "\n");
    std::printf("sweep: %zu of %zu points done (%ld failed this run), %.0f points/min this run -> %s/results.csv\n",
                done.size(), design.size(), failed.load(), 60.0 * finished / std::max(elapsed, 1e-9), a->out.c_str());
    if (!complete) std::printf("sweep: incomplete; continue with: burrow sweep %s --out %s --resume\n", a->sweep.c_str(), a->out.c_str());
    if (complete && !a->no_plots) {
      std::string why;
      int c_adv = 2 + static_cast<int>(spec.parameters.size()) + 10, c_epm = c_adv + 1, c_w = c_adv - 3;
      bool ok = Plot(a->out, {"pareto", "Energy per metre against advance per cycle", "advance per cycle [m]",
                              "energy per metre [J/m]",
                              {{"design points", "results.csv", std::to_string(c_adv) + ":" + std::to_string(c_epm),
                                "points pt 7 ps 0.6"}},
                              false, true}, &why);
      if (ok && spec.parameters.size() == 1)
        ok = Plot(a->out, {"response", "W_tot against " + spec.parameters[0].key, spec.parameters[0].key, "W_tot [J]",
                           {{"W_tot", "results.csv", "3:" + std::to_string(c_w), "linespoints pt 7"}},
                           spec.parameters[0].log, true}, &why);
      if (ok && spec.parameters.size() == 2) {
        // two-parameter maps: advance per cycle and energy per metre over the plane
        for (auto [name, col, label] : {std::tuple{"map_advance", c_adv, "advance per cycle [m]"},
                                        std::tuple{"map_energy", c_epm, "energy per metre [J/m]"}})
          ok = ok && Plot(a->out, {name, std::string(label) + " over the design plane", spec.parameters[0].key,
                                   spec.parameters[1].key,
                                   {{label, "results.csv", "3:4:" + std::to_string(col), "points pt 5 ps 2.5 palette"}},
                                   spec.parameters[0].log, spec.parameters[1].log, "set key off\nset colorbox"},
                          &why);
      }
      if (!ok) std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", why.c_str());
    }
    if (interrupted)
      throw Interrupted("sweep stopped after " + std::to_string(done.size()) + " of " + std::to_string(design.size()) +
                        " points; continue with --resume");
  });
}

}  // namespace burrow::cli
