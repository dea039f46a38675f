#!/usr/bin/env python3
"""Groups a `perf report --sort srcline` of burrow's DEM engine into the parts of a step.

Usage: perf report -i perf.data --no-children --sort sym,srcline --stdio | bench/profile_breakdown.py engine.cpp
Samples in KickDrift count as KickDrift whatever line they map to (its body is vector accessors
inlined from the standard library); the others are split by the engine.cpp line they map to.
The line ranges are found from markers in dem_reference/engine.cpp (function heads and the
outline comments of ComputeForces), so they follow edits of the file.
"""
import re, sys

src = open(sys.argv[1]).read().splitlines()
def find(pat, start=0):
    for k in range(start, len(src)):
        if re.search(pat, src[k]):
            return k + 1
    raise SystemExit("marker not found: " + pat)

kern0 = find(r"^template <bool kTangential>")
kern1 = find(r"^// small scenes run on fewer threads")
blocks0 = find(r"^void PrepareBlocks")
reb0 = find(r"^struct CellGrid")
reb1 = find(r"^struct ForceStats")
eval0 = find(r"^template <bool kRot, bool kTang>")
cf0 = find(r"^ForceStats ComputeForces")
cross0 = find(r"// 1. cross entries into the pair buffer", cf0)
seed0 = find(r"// 2. per block: seed with gravity", cf0)
row0 = find(r"// own row, in-block part", cf0)
walls0 = find(r"        // walls$", cf0)
kick0 = find(r"        if \(kick\) \{", cf0)
cf1 = find(r"^  return ForceStats", cf0)
drift0 = find(r"^DriftStats KickDrift")
drift1 = find(r"^bool AllFinite")
parts = [
    ("Hertz-Mindlin kernel (normal, damping, tangential history, Coulomb)", kern0, kern1),
    ("pair geometry: distance, normal, relative contact velocity (EvalPair)", eval0, cf0),
    ("seeding F with gravity, row set-up, cross-block pairs (2 threads)", cross0, row0),
    ("pair loop and accumulation of F_i, F_j, torques", row0, walls0),
    ("walls (floor, cylinder)", walls0, kick0),
    ("closing half kick (fused)", kick0, cf1 + 1),
    ("opening half kick + drift + skin check (KickDrift)", drift0, drift1),
    ("neighbour list rebuild, blocks", blocks0, reb1),
]
tot = {p[0]: 0.0 for p in parts}
other = {}
for line in sys.stdin:
    m = re.match(r"\s*([0-9.]+)%\s+\[[.k]\]\s+(.*?)\s{2,}(\S+?)(?::(\d+))?\s*$", line)
    if not m:
        continue
    pct, sym, f, ln = float(m.group(1)), m.group(2), m.group(3), int(m.group(4) or 0)
    hit = None
    if "KickDrift" in sym:
        hit = parts[6][0]
    elif f.endswith("engine.cpp"):
        for name, a, b in parts:
            if a <= ln < b:
                hit = name
                break
    if hit:
        tot[hit] += pct
    else:
        key = ("%s (%s)" % (sym.split("(")[0].strip()[:60], f)) if "ComputeForces" in sym else sym[:70]
        other[key] = other.get(key, 0) + pct
print("| part of the step | share of samples |\n|---|---|")
for name, _, _ in parts:
    print("| %s | %.1f%% |" % (name, tot[name]))
rest = sorted(other.items(), key=lambda kv: -kv[1])
for k, v in rest[:6]:
    if v >= 0.5:
        print("| %s | %.1f%% |" % (k, v))
print("| everything else | %.1f%% |" % sum(v for k, v in rest[6:] + [kv for kv in rest[:6] if kv[1] < 0.5]))
