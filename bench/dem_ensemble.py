#!/usr/bin/env python3
"""The DEM's own scatter: the compact cycle with several packings (dem.seed; 1/6 and 15 g:
1-3, 1 g: 1-4, the same resolution) and at 1 g at three resolutions, against which the ROM's error
against the DEM is read.

For each quantity of the work-precision set it prints the DEM value of every run, the mean, the
sample standard deviation and the coefficient of variation over the seeds, the finest run
(particle scale 0.64, twice the grains), and the ROM (defaults and DEM-calibrated, from `burrow
run --json -` on the same scene) with its error against the seed mean in units of the seeds'
standard deviation.
    python3 bench/dem_ensemble.py [path/to/burrow] > bench/results/dem_ensemble.md
Inputs: data/dem/N1_6, N1, N15 (seed 1), data/dem/seeds/*, data/dem/wp/seed2..4, data/dem/wp/ps*.
"""
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
BURROW = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "src", "cli", "burrow")
# gravity: (its seed runs, its resolution runs, its scene)
GRAVITIES = {
    "1/6 g": ({"seed 1": "data/dem/N1_6", "seed 2": "data/dem/seeds/N1_6_s2", "seed 3": "data/dem/seeds/N1_6_s3"}, {},
              "data/dem/N1_6/scene.toml"),
    "1 g": ({"seed 1": "data/dem/N1", "seed 2": "data/dem/wp/seed2", "seed 3": "data/dem/wp/seed3",
             "seed 4": "data/dem/wp/seed4"},
            {"particle scale 1.2": "data/dem/wp/ps1.2", "particle scale 1.0": "data/dem/wp/ps1.0",
             "particle scale 0.64 (finest)": "data/dem/wp/ps0.64"}, "data/dem/N1/scene.toml"),
    "15 g": ({"seed 1": "data/dem/N15", "seed 2": "data/dem/seeds/N15_s2", "seed 3": "data/dem/seeds/N15_s3"}, {},
             "data/dem/N15/scene.toml"),
}


def stage(s, name):
    return next((x for x in s["stages"] if x["name"] == name), None)


# name: (unit, getter)
QUANTITIES = {
    "F_S,r,target": ("N", lambda s: s["F_S_r_target"]),
    "ER_S after SE": ("-", lambda s: stage(s, "SE")["ER_S_end"]),
    "v_S,r mean in SE": ("m/s", lambda s: stage(s, "SE")["v_S_r_mean"]),
    "Q_T after TPO": ("N", lambda s: stage(s, "TPO")["Q_T_end"]),
    "F_Tcyl,r,target": ("N", lambda s: s["F_Tcyl_r_target"]),
    "ER_T after TAE": ("-", lambda s: stage(s, "TAE")["ER_T_end"] if stage(s, "TAE") else None),
    "W_SE": ("J", lambda s: s["work"]["W_SE"]),
    "W_tot": ("J", lambda s: s["work"]["W_tot"] if stage(s, "TAC") else None),
}


def load(folder):
    path = os.path.join(ROOT, folder, "summary.json")
    if not os.path.exists(path):
        sys.exit("dem_ensemble: %s missing (bash scripts/dem_reference_data.sh %s)" % (path, folder[9:]))
    with open(path) as f:
        return json.load(f)


def rom(scene, params):
    cmd = [BURROW, "run", os.path.join(ROOT, scene), "--json", "-"]
    if params:
        cmd += ["--params", os.path.join(ROOT, params)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def ends(s):
    return " ".join(x["end"] for x in s["stages"] if x.get("cycle", 1) == 1)


def fmt(v):
    return "-" if v is None else "%.4g" % v


def table(title, seeds, res, roms):
    print("\n## %s\n\nStage ends:\n" % title)
    for k, s in list(seeds.items()) + list(res.items()) + list(roms.items()):
        print("- %s: %s (status %s)" % (k, ends(s), s["status"]))
    cols = list(seeds) + ["seed mean", "seed std", "CV"] + list(res) + list(roms)
    print("\n| quantity | unit | " + " | ".join(cols) + " |")
    print("|---|---|" + "---|" * len(cols))
    for q, (unit, get) in QUANTITIES.items():
        vals = [get(s) for s in seeds.values()]
        have = [v for v in vals if v is not None]
        mean = statistics.mean(have) if have else None
        sd = statistics.stdev(have) if len(have) > 1 else None
        cv = sd / abs(mean) if sd is not None and mean else None
        row = [fmt(v) for v in vals] + [fmt(mean), fmt(sd), "-" if cv is None else "%.0f %%" % (100 * cv)]
        row += [fmt(get(s)) for s in res.values()]
        for s in roms.values():
            v = get(s)
            z = "" if v is None or sd in (None, 0) else " (%+.1f sd, %+.0f %%)" % ((v - mean) / sd, 100 * (v - mean) / abs(mean))
            row.append(fmt(v) + z)
        print("| %s | %s | %s |" % (q, unit, " | ".join(row)))


def main():
    print("# The DEM's scatter, and the ROM inside it\n")
    print("Regenerate: `python3 bench/dem_ensemble.py > bench/results/dem_ensemble.md` (reads data/dem/; runs "
          "the ROM on each gravity's scene.toml; the DEM-calibrated set was fitted at 1/6 and 15 g to the seed-1 "
          "runs, 1 g held out). W_tot and the later stages only for packings that completed the cycle.")
    for title, (seeds, res, scene) in GRAVITIES.items():
        roms = {"ROM, scene defaults": rom(scene, None),
                "ROM, DEM-calibrated": rom(scene, "data/calibrated/dem_cycle.toml")}
        table(title, {k: load(v) for k, v in seeds.items()}, {k: load(v) for k, v in res.items()}, roms)
    print("\nsd: the sample standard deviation over the seeds that have the quantity; a ROM value within "
          "about 2 sd of the seed mean is as close to the DEM as another packing of the same DEM.")


if __name__ == "__main__":
    main()
