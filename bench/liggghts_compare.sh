#!/usr/bin/env bash
# burrow's DEM against LIGGGHTS 3.8 on the same settled 40,000-grain bed, in one run.
# Runs burrow on 1 and 2 OpenMP threads and LIGGGHTS with mpirun -np 1 and -np 2, the same number of
# steps from the same saved bed, each `repeats` times (interleaved, so load changes hit all four
# alike), and writes bench/results/liggghts_compare.md and .json with medians and ratios.
#
# Usage: bench/liggghts_compare.sh [build_dir] [steps] [repeats]
#   build_dir  a build with the liggghts_compare target (default build-lig)
#   steps      steps per measurement (default 2000)
#   repeats    measurements per configuration (default 3)
# BASE_EXE=<path>: also time an earlier liggghts_compare binary (before/after an engine change) in
# the same run, reported as "burrow (base)".
# The bed is prepared once (prepare + relax: ~15 min on a busy 2-core machine) and cached in
# <build_dir>/liggghts_compare/bed.txt.
# Needs: liggghts, mpirun (Debian packages liggghts, openmpi-bin; scripts/install-deps.sh), python3.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build-lig}" && pwd)
steps=${2:-2000}
repeats=${3:-3}
exe=$build/bench/liggghts_compare
dir=$build/liggghts_compare
out=$root/bench/results
mkdir -p "$dir" "$out"
[ -x "$exe" ] || { echo "liggghts_compare.sh: build $exe first (cmake --build $build --target liggghts_compare)" >&2; exit 1; }
command -v liggghts >/dev/null || { echo "liggghts_compare.sh: liggghts not found (apt-get install liggghts)" >&2; exit 1; }

# OpenMPI refuses to run as root without these
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# OpenMP threads sleep at barriers instead of spinning: on a shared machine a spinning barrier
# waits for a time slice (docs/dem.md); it costs ~10 us per step here, < 1% of a step
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
t_start=$(date +%s)
if [ ! -f "$dir/bed.txt" ]; then
  echo "preparing the bed (once) ..." >&2
  "$exe" prepare "$dir" > "$dir/prepare.json" 2> "$dir/prepare.log"
  # the stiff bed still breathes after prepare: an overdamped relaxation, then a long free one
  "$exe" relax "$dir" 3000 3000 > "$dir/relax1.json" 2>> "$dir/prepare.log"
  "$exe" relax "$dir" 0 8000 > "$dir/relax2.json" 2>> "$dir/prepare.log"
  python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
p = json.load(open(d + "/prepare.json")); r = json.load(open(d + "/relax2.json"))
p.update(pair_contacts=r["pair_contacts"], coordination_pairs=r["coordination_pairs"], ke_ratio=r["ke_ratio"],
         relaxed_steps=6000 + r["relaxed_steps"])
json.dump(p, open(d + "/prepare.json", "w"))
PY
fi
"$exe" export "$dir" "$steps" > "$dir/export.json"

runs=$dir/runs.jsonl
if [ -z "${REPORT_ONLY:-}" ]; then  # REPORT_ONLY=1: rewrite the report from the last runs.jsonl
: > "$runs"
load() { cut -d' ' -f1 /proc/loadavg; }
for rep in $(seq 1 "$repeats"); do
  for t in 1 2; do
    l=$(load)
    cmd="$exe run $dir $steps $t 1"
    echo "rep $rep: burrow $t thread(s), load $l" >&2
    line=$($cmd)
    echo "{\"load\": $l, \"rep\": $rep, \"command\": \"$cmd\", \"result\": $line}" >> "$runs"
  done
  if [ -n "${BASE_EXE:-}" ]; then
    for t in 1 2; do
      l=$(load)
      cmd="$BASE_EXE run $dir $steps $t 1"
      echo "rep $rep: burrow base $t thread(s), load $l" >&2
      line=$($cmd)
      echo "{\"load\": $l, \"rep\": $rep, \"base\": true, \"command\": \"$cmd\", \"result\": $line}" >> "$runs"
    done
  fi
  for np in 1 2; do
    l=$(load)
    log=$dir/log.np$np.rep$rep
    cmd="mpirun -np $np --bind-to none liggghts -in in.bench -log $log -echo none -screen /dev/null"
    echo "rep $rep: LIGGGHTS $np rank(s), load $l" >&2
    (cd "$dir" && $cmd)
    echo "{\"load\": $l, \"rep\": $rep, \"command\": \"cd $dir && $cmd\", \"liggghts_log\": \"$log\", \"ranks\": $np}" >> "$runs"
  done
done
fi
t_total=$(( $(date +%s) - t_start ))

python3 - "$runs" "$dir" "$out" "$steps" "$repeats" "$t_total" <<'EOF'
import json, os, re, statistics, subprocess, sys, datetime, platform
runs_path, bed_dir, out, steps, repeats, t_total = sys.argv[1:]
steps, repeats = int(steps), int(repeats)
runs = [json.loads(l) for l in open(runs_path)]
prep = json.load(open(os.path.join(bed_dir, "prepare.json")))
exp = json.load(open(os.path.join(bed_dir, "export.json")))

def parse_liggghts(path):
    text = open(path, errors="replace").read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        raise SystemExit("no loop time in " + path)
    loop, procs, nsteps, atoms = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
    rows = []
    lines = text.splitlines()
    for k, l in enumerate(lines):
        if l.split()[:2] == ["Step", "Atoms"]:
            for r in lines[k + 1:]:
                f = r.split()
                if not f or not re.match(r"^\d+$", f[0]):
                    break
                rows.append([float(x) for x in f])
    times = {}
    for key in ("Pair", "Neigh", "Comm", "Outpt", "Other", "Modify"):
        mm = re.search(key + r"\s+time \(%\) = ([0-9.eE+-]+) \(([0-9.eE+-]+)\)", text)
        if mm:
            times[key.lower()] = float(mm.group(2))
    builds = re.search(r"Neighbor list builds = (\d+)", text)
    return dict(loop_s=loop, ranks=procs, steps=nsteps, particles=atoms,
                particle_steps_per_s=nsteps * atoms / loop,
                ke_start_J=rows[0][2] + rows[0][3], ke_end_J=rows[-1][2] + rows[-1][3],
                contacts_start=rows[0][4] / 2, contacts_end=rows[-1][4] / 2, virial_start_Nm=rows[0][5],
                atoms_end=int(rows[-1][1]), timing_percent=times,
                neighbor_builds=int(builds.group(1)) if builds else None)

series = {"burrow_1": [], "burrow_2": [], "liggghts_1": [], "liggghts_2": []}
for r in runs:
    if "result" in r:
        d = dict(r["result"]); d["load"] = r["load"]; d["command"] = r["command"]
        series.setdefault(("base_%d" if r.get("base") else "burrow_%d") % d["threads"], []).append(d)
    else:
        d = parse_liggghts(r["liggghts_log"]); d["load"] = r["load"]; d["command"] = r["command"]
        series["liggghts_%d" % r["ranks"]].append(d)
med = {k: statistics.median(x["particle_steps_per_s"] for x in v) for k, v in series.items()}
loads = [r["load"] for r in runs]
cpu = ""
try:
    cpu = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")][0]
except Exception:
    pass
info = dict(date=datetime.datetime.now().astimezone().isoformat(timespec="seconds"), nproc=os.cpu_count(), cpu=cpu,
            kernel=platform.release(), load_min=min(loads), load_max=max(loads), total_s=int(t_total),
            liggghts=subprocess.run(["dpkg-query", "-W", "-f=${Version}", "liggghts"], capture_output=True, text=True).stdout,
            omp_wait_policy=os.environ.get("OMP_WAIT_POLICY", "(default)"))
result = dict(machine=info, steps=steps, repeats=repeats, bed=prep, export=exp, median_particle_steps_per_s=med,
              ratio_burrow_over_liggghts={"1": med["burrow_1"] / med["liggghts_1"], "2": med["burrow_2"] / med["liggghts_2"]},
              runs=series)
json.dump(result, open(os.path.join(out, "liggghts_compare.json"), "w"), indent=1)

b1, l1 = series["burrow_1"][0], series["liggghts_1"][0]
def M(x): return "%.2f M" % (x / 1e6)
def all_(k): return ", ".join(M(x["particle_steps_per_s"]) + " (load %.1f)" % x["load"] for x in series[k])
md = []
md.append("# burrow DEM against LIGGGHTS %s on the same settled bed\n" % info["liggghts"])
md.append("Written by `bench/liggghts_compare.sh` on %s; %d cores (%s), load average %.1f-%.1f during the runs "
          "(the machine is shared with other engineers' builds; all numbers are medians of %d runs, "
          "interleaved). Total run %d s.\n" % (info["date"], info["nproc"], info["cpu"], info["load_min"], info["load_max"],
                                               repeats, int(t_total)))
md.append("Scene: %d grains, radii uniform in [0.9, 1.1] mm, quartz sand (G = 32 GPa, nu = 0.19, 2650 kg/m3, "
          "e = 0.5, mu = 0.275), steel floor and chamber cylinder R_c = 45 mm (E = 187 GPa, nu = 0.265, "
          "grain-wall mu = 0.275), free rotation, g = 9.81 m/s2, dt = %.4g s (0.2 T_R), skin 0.33 mm, "
          "%d steps from the saved bed, both starting with zero tangential history.\n" % (prep["particles"], prep["dt_s"], steps))
n = prep["particles"]
md.append("Bed (as saved): %d grain-grain contacts = **%.2f contacts per grain** (%.2f counting its %d floor and %d "
          "cylinder contacts), core porosity %.3f, bed top %.1f mm, KE/(M g d) = %.2g.\n" % (
              exp["pair_contacts"], 2.0 * exp["pair_contacts"] / n,
              (2.0 * exp["pair_contacts"] + exp["floor_contacts"] + exp["cylinder_contacts"]) / n, exp["floor_contacts"],
              exp["cylinder_contacts"], prep["porosity_core"], 1e3 * prep["bed_top_m"], prep["ke_ratio"]))
md.append("| engine | particle-steps/s (median) | all runs | burrow / LIGGGHTS |\n|---|---|---|---|")
md.append("| burrow, 1 thread | **%s** | %s | **%.2f** |" % (M(med["burrow_1"]), all_("burrow_1"), result["ratio_burrow_over_liggghts"]["1"]))
md.append("| LIGGGHTS, 1 rank | **%s** | %s | |" % (M(med["liggghts_1"]), all_("liggghts_1")))
md.append("| burrow, 2 threads | **%s** | %s | **%.2f** |" % (M(med["burrow_2"]), all_("burrow_2"), result["ratio_burrow_over_liggghts"]["2"]))
md.append("| LIGGGHTS, 2 ranks | **%s** | %s | |" % (M(med["liggghts_2"]), all_("liggghts_2")))
for t in (1, 2):
    k = "base_%d" % t
    if k in series:
        md.append("| burrow (base: `%s`), %d thread(s) | %s | %s | %.2f |" % (
            os.path.basename(series[k][0]["command"].split()[0]), t, M(med[k]), all_(k), med[k] / med["liggghts_%d" % t]))
md.append("")
md.append("Same physics, checked at the start and the end of the runs (first repeat):\n")
md.append("| quantity | burrow | LIGGGHTS |\n|---|---|---|")
md.append("| pair contacts at the start | %d | %d |" % (b1["contacts_start"], l1["contacts_start"]))
md.append("| pair contacts at the end | %d | %d |" % (b1["contacts_end"], l1["contacts_end"]))
md.append("| pair virial sum r.F at the start [N m] | %.6g | %.6g |" % (b1["virial_start_Nm"], l1["virial_start_Nm"]))
md.append("| kinetic energy (incl. rotation) at the start [J] | %.4g | %.4g |" % (b1["ke_start_J"], l1["ke_start_J"]))
md.append("| kinetic energy after %d steps [J] | %.4g | %.4g |" % (steps, b1["ke_end_J"], l1["ke_end_J"]))
md.append("| neighbour list rebuilds | %d | %s |" % (b1["rebuilds"], l1["neighbor_builds"]))
md.append("| particles at the end | %d | %d |" % (b1["particles"], l1["atoms_end"]))
md.append("")
md.append("LIGGGHTS' own timing breakdown (1 rank, first repeat, % of loop): " +
          ", ".join("%s %.1f" % (k, v) for k, v in l1["timing_percent"].items()) + ".\n")
md.append("Commands (from `%s`):\n" % os.path.relpath(bed_dir))
md.append("```")
seen = set()
for k in [k for k in ("burrow_1", "burrow_2", "liggghts_1", "liggghts_2", "base_1", "base_2") if k in series]:
    c = series[k][0]["command"]
    md.append(c)
md.append("```\n")
md.append("burrow's time is the wall time of `DemAdvance` for the steps (the set-up list build and force "
          "evaluation are outside, as LIGGGHTS' setup is outside its `Loop time`). The numbers are particle-steps per "
          "second = steps x particles / loop time.")
open(os.path.join(out, "liggghts_compare.md"), "w").write("\n".join(md) + "\n")
print("\n".join(md))
EOF
