#!/usr/bin/env bash
# Regenerates every ROM-against-DEM result (docs/rom_vs_dem.md) from the DEM reference
# data in data/dem/ (scripts/dem_reference_data.sh makes it; this script runs only the ROM, ~1-2 min):
#   bench/results/rom_vs_dem/             the cycle at 1/6, 1, 15 g, the scene's ROM defaults
#   bench/results/rom_vs_dem_calibrated/  the same with the DEM-calibrated set (1 g held out)
#   bench/results/rom_vs_dem_se/          the shaft expansion alone (data/dem/se/*)
#   bench/results/rom_vs_dem_ip/          the initial penetration alone (data/dem/ip/*)
#   bench/results/engines/                the work-precision study across engines (data/dem/wp/*)
#   bench/results/dem_ensemble.md         the DEM's packing scatter at 1 g, the ROM inside it
#   bench/results/scaling_check.md        both engines against the study's Table 2 scaling
# Usage: bash bench/rom_vs_dem.sh [REPEATS=9]   (BURROW=path/to/burrow overrides the tool)
set -euo pipefail
cd "$(dirname "$0")/.."
BURROW=${BURROW:-build/src/cli/burrow}
repeats=${1:-9}
[ -x "$BURROW" ] || { echo "rom_vs_dem: $BURROW not found: build first (bash scripts/main.sh)" >&2; exit 2; }
cal=data/calibrated/dem_cycle.toml
run() { echo "rom_vs_dem: burrow $*" >&2; "$BURROW" "$@" > /dev/null; }
run bench --against-dem data/dem/N1_6 data/dem/N1 data/dem/N15 --repeats "$repeats" --out bench/results/rom_vs_dem
run bench --against-dem data/dem/N1_6 data/dem/N1 data/dem/N15 --params "$cal" --repeats "$repeats" \
  --out bench/results/rom_vs_dem_calibrated
if [ -d data/dem/se ]; then
  run bench --against-dem data/dem/se/N1_6 data/dem/se/N1 data/dem/se/N15 --params "$cal" --repeats "$repeats" \
    --out bench/results/rom_vs_dem_se
fi
run bench --against-dem data/dem/ip/N1_6 data/dem/ip/N1 data/dem/ip/N15 --repeats "$repeats" --out bench/results/rom_vs_dem_ip
run bench --against-dem data/dem/wp/* --reference data/dem/wp/ps0.64 --variant "$cal" --repeats "$repeats" \
  --out bench/results/engines
echo "rom_vs_dem: python3 bench/dem_ensemble.py" >&2
python3 bench/dem_ensemble.py "$BURROW" > bench/results/dem_ensemble.md.partial
mv bench/results/dem_ensemble.md.partial bench/results/dem_ensemble.md
echo "rom_vs_dem: python3 bench/scaling_check.py" >&2
python3 bench/scaling_check.py > bench/results/scaling_check.md.partial
mv bench/results/scaling_check.md.partial bench/results/scaling_check.md
echo "rom_vs_dem: done (bench/results/)" >&2
