#!/usr/bin/env bash
# The skip options of the DEM (docs/dem_cycle.md "Skipping what a scene doesn't need"):
# what each saves in time and what it changes in the forces, in one run on bench/dem_skip.toml
# (~3,000 grains, 1 thread, OMP_WAIT_POLICY=passive):
#   (a) the probe installed by the IP against wished in place: installation time; the radial force
#       of the grains on the installed shaft (first row of the peak test) and F_S,r at ER_S = 0.005;
#   (b) far-field freezing (dem.freeze_distance) on against off: IP wall and CPU time, grains
#       frozen, the IP's force-depth curve Q_T(z) against the unfrozen one; for scale, the same
#       comparison for an unfrozen IP 0.1 % faster (how far the curve moves on any small change);
#   (c) dem.record_every = 100 against 0 (no time series): the cycle's time.
# The cycle runs only for a moment (dem.max_stage_time) after a short peak test (dem.peak_expansion).
# Every configuration runs `repeats` times (interleaved); the report gives medians, wall and CPU
# (user + sys) time, and the load average before and after.
#
# Usage: bench/dem_skip.sh [build_dir] [repeats] [freezing settings, comma-separated: d or d:v]
#   d = dem.freeze_distance [m], v = dem.freeze_velocity [m/s] (default: the key's default)
#   defaults: build, 1, 0.012,0.024
# Writes bench/results/dem_skip.txt; run files in <build_dir>/dem_skip/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
repeats=${2:-1}
distances=${3:-0.012,0.024}
exe=$build/src/cli/burrow
[ -x "$exe" ] || { echo "dem_skip.sh: build $exe first (cmake --build $build --target burrow)" >&2; exit 1; }
export OMP_WAIT_POLICY=passive
python3 - "$root" "$build" "$exe" "$repeats" "$distances" <<'PY'
import csv, json, os, resource, shutil, statistics, subprocess, sys, time

root, build, exe, repeats, distances = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
scene = f"{root}/bench/dem_skip.toml"
work = f"{build}/dem_skip"
os.makedirs(work, exist_ok=True)
bed_cache = f"{work}/cache"
load0 = open("/proc/loadavg").read().split()[:3]
t_start = time.time()


def run(name, stage, sets, cache=bed_cache):
    """one burrow dem run; returns (summary, wall [s], cpu [s], folder)"""
    out = f"{work}/{name}"
    shutil.rmtree(out, ignore_errors=True)
    cmd = [exe, "dem", scene, "--stage", stage, "--threads", "1", "--no-plots", "--cache-dir", cache,
           "--out", out, "--json", f"{out}.json"]
    for s in sets:
        cmd += ["--set", s]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    open(f"{out}.log", "w").write(" ".join(cmd) + "\n" + p.stdout + p.stderr)
    if p.returncode not in (0, 3):
        sys.exit(f"dem_skip.sh: {name} failed ({p.returncode}): see {out}.log")
    return json.load(open(f"{out}.json")), wall, cpu, out


def fresh_cache(name):
    """a cache folder holding only the settled bed (the wished-in-place installation is timed anew)"""
    d = f"{work}/cache_{name}"
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    for f in os.listdir(bed_cache):
        if f.endswith(".bed") and ".installed" not in f:
            shutil.copy(f"{bed_cache}/{f}", d)
    return d


def ip_curve(folder):
    rows = list(csv.DictReader(open(f"{folder}/ip.csv")))
    return [float(r["depth_m"]) for r in rows], [float(r["Q_T_N"]) for r in rows]


def interp(x, xs, ys):
    if x <= xs[0]:
        return ys[0]
    for k in range(1, len(xs)):
        if xs[k] >= x:
            a = (x - xs[k - 1]) / (xs[k] - xs[k - 1]) if xs[k] > xs[k - 1] else 0.0
            return ys[k - 1] + a * (ys[k] - ys[k - 1])
    return ys[-1]


def installed_radial_force(folder):
    """[N] median filtered F_S,r of the peak test's rows at ER_S <= 0.002 (the installed shaft)"""
    rows = [r for r in csv.DictReader(open(f"{folder}/peak_test.csv")) if float(r["ER_S"]) <= 0.002]
    return statistics.median(float(r["F_S_r_N"]) for r in rows) if rows else float("nan")


bed, _, _, _ = run("bed", "bed", [])
short_cycle = ["dem.peak_expansion=0.005", "dem.max_stage_time=0.002"]
dists = [d for d in distances.split(",") if d]


def freeze_sets(d):
    dv = d.split(":")
    return [f"dem.freeze_distance={dv[0]}"] + ([f"dem.freeze_velocity={dv[1]}"] if len(dv) > 1 else [])


ip_velocity = 0.4  # [m/s] bench/dem_skip.toml's ip.velocity
res = {k: [] for k in ["ip_off", "ip_perturbed"] + [f"ip_freeze_{d}" for d in dists] +
       ["inst_ip", "inst_wip", "rec100", "rec0"]}
for rep in range(repeats):
    res["ip_off"].append(run("ip_off", "ip", []))
    res["ip_perturbed"].append(run("ip_perturbed", "ip", [f"ip.velocity={ip_velocity * 1.001}"]))
    for d in dists:
        res[f"ip_freeze_{d}"].append(run(f"ip_freeze_{d}", "ip", freeze_sets(d)))
    res["inst_ip"].append(run("inst_ip", "cycle", short_cycle + ["ip.install=ip"]))
    c = fresh_cache("wip")
    res["inst_wip"].append(run("inst_wip", "cycle", short_cycle + ["ip.install=wished_in_place"], c))
    # (c) the same wished-in-place cycle with and without the time series (a second install cache
    # hit, when the installed state is cached, makes both runs the cycle alone)
    longer = ["dem.peak_expansion=0.005", "dem.max_stage_time=0.02", "ip.install=wished_in_place"]
    res["rec100"].append(run("rec100", "cycle", longer + ["dem.record_every=100"], c))
    res["rec0"].append(run("rec0", "cycle", longer + ["dem.record_every=0"], c))
load1 = open("/proc/loadavg").read().split()[:3]

med = statistics.median
L = []
L.append("# bench/dem_skip.sh: what the DEM's skip options save and change")
L.append(f"scene bench/dem_skip.toml: {bed['bed']['particles']} grains, 1 thread, OMP_WAIT_POLICY=passive, "
         f"{repeats} repeat(s), medians; {time.strftime('%Y-%m-%d %H:%M')}, {time.time() - t_start:.0f} s in all")
L.append(f"load average (1, 5, 15 min) before {' '.join(load0)}, after {' '.join(load1)} "
         f"(a shared 2-core machine: wall times are inflated by the load, CPU times much less)")
L.append("")

# (a) installation
ip_wall = med(r[0]["ip"]["wall_time_s"] for r in res["inst_ip"])
wip_wall = med(r[0]["install"]["wall_time_s"] for r in res["inst_wip"])
F0_ip = med(installed_radial_force(r[3]) for r in res["inst_ip"])
F0_wip = med(installed_radial_force(r[3]) for r in res["inst_wip"])
Fp_ip = med(r[0]["peak_test"]["F_S_r_peak"] for r in res["inst_ip"])
Fp_wip = med(r[0]["peak_test"]["F_S_r_peak"] for r in res["inst_wip"])
L.append("(a) probe installation: IP (pushed to ip.depth) against wished in place (ip.install)")
L.append(f"  install wall time       IP {ip_wall:.1f} s ({med(r[0]['ip']['steps'] for r in res['inst_ip'])} steps), "
         f"wished in place {wip_wall:.1f} s ({med(r[0]['install']['settle_steps'] for r in res['inst_wip'])} "
         f"settling steps, {med(r[0]['install']['removed_grains'] for r in res['inst_wip'])} grains removed): "
         f"saves {ip_wall - wip_wall:.1f} s ({100 * (1 - wip_wall / ip_wall):.0f} %)")
L.append(f"  F_S,r on the installed shaft (peak test, ER_S <= 0.002) IP {F0_ip:.4g} N, wished in place {F0_wip:.4g} N "
         f"({100 * (F0_wip / F0_ip - 1):+.0f} %)")
L.append(f"  F_S,r,peak to ER_S 0.005 at cycle.peak_velocity     IP {Fp_ip:.4g} N, wished in place {Fp_wip:.4g} N "
         f"({100 * (Fp_wip / Fp_ip - 1):+.0f} %)")
L.append(f"  Q_S,max of the IP (enters the TAE target; 0 when wished in place) "
         f"{med(r[0]['ip']['Q_S_max'] for r in res['inst_ip']):.4g} N")
L.append("")

# (b) freezing
off = res["ip_off"]
w_off, c_off = med(r[0]["ip"]["wall_time_s"] for r in off), med(r[2] for r in off)
d_off, q_off = ip_curve(off[0][3])
depth_end = off[0][0]["ip"]["depth"]
L.append("(b) far-field freezing (dem.freeze_distance, dem.freeze_velocity = default) in the IP")
L.append(f"  off: IP {w_off:.1f} s wall, process {c_off:.1f} s CPU, Q_T at the end "
         f"{off[0][0]['ip']['Q_T_end']:.4g} N, Q_S,max {off[0][0]['ip']['Q_S_max']:.4g} N")
for d in ["perturbed"] + dists:
    rs = res["ip_perturbed"] if d == "perturbed" else res[f"ip_freeze_{d}"]
    w, c = med(r[0]["ip"]["wall_time_s"] for r in rs), med(r[2] for r in rs)
    dd, qq = ip_curve(rs[0][3])
    # Q_T(z) against the unfrozen curve at the unfrozen run's depths, deeper than 10 % of the push
    pts = [(z, q, interp(z, dd, qq)) for z, q in zip(d_off, q_off) if z >= 0.1 * depth_end]
    mean_off = sum(p[1] for p in pts) / len(pts)
    mean_diff = sum(p[2] - p[1] for p in pts) / len(pts)
    mean_abs = sum(abs(p[2] - p[1]) for p in pts) / len(pts)
    dv = d.split(":")
    name = ("unfrozen, ip.velocity x 1.001 (the scale of the differences)" if d == "perturbed" else
            f"d = {float(dv[0]) * 1e3:.0f} mm" + (f", v = {dv[1]} m/s" if len(dv) > 1 else ""))
    L.append(f"  {name}: IP {w:.1f} s wall ({100 * (1 - w / w_off):+.0f} % saved), {c:.1f} s CPU; "
             f"{rs[0][0]['ip']['frozen_grains_mean']:.0f} grains frozen on average of {bed['bed']['particles']}; "
             f"Q_T: mean difference {mean_diff:+.4g} N ({100 * mean_diff / mean_off:+.1f} % of the mean "
             f"{mean_off:.4g} N), mean |difference| {mean_abs:.4g} N ({100 * mean_abs / mean_off:.1f} %), "
             f"Q_T,end {rs[0][0]['ip']['Q_T_end']:.4g} N, Q_S,max {rs[0][0]['ip']['Q_S_max']:.4g} N, "
             f"status {rs[0][0]['status']}")
L.append("")

# (c) recording
w100 = med(r[0]["cycle_solver"]["wall_time_s"] for r in res["rec100"])
w0 = med(r[0]["cycle_solver"]["wall_time_s"] for r in res["rec0"])
n = med(r[0]["cycle_solver"]["steps"] for r in res["rec0"])
L.append("(c) the cycle's time series: dem.record_every = 100 against 0")
L.append(f"  cycle ({n} steps, after a wished-in-place install): {w100:.2f} s with the series, {w0:.2f} s without "
         f"({100 * (1 - w0 / w100):+.1f} %); CPU of the whole process {med(r[2] for r in res['rec100']):.1f} s "
         f"against {med(r[2] for r in res['rec0']):.1f} s")
text = "\n".join(L) + "\n"
os.makedirs(f"{root}/bench/results", exist_ok=True)
open(f"{root}/bench/results/dem_skip.txt", "w").write(text)
print(text, end="")
PY
