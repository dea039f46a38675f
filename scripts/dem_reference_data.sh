#!/usr/bin/env bash
# Regenerates the DEM reference data of data/dem/: the compact burrowing cycle
# (scenes/dem_cycle.toml) at 1/6, 1 and 15 g, each with its summary, time series, peak test, bed
# report, resolved scene and a provenance file (command, version, commit, wall time, machine);
# the work-precision set wp/*, the initial penetration alone ip/* (bench/dem_skip.toml) and the
# shaft expansion alone se/*.
#   bash scripts/dem_reference_data.sh            # all three (about 1-2 h on 2 quiet cores)
#   bash scripts/dem_reference_data.sh N1         # one of N1_6, N1, N15 (or N1_G0.4: 1 g, 15 g's stiffness)
#   bash scripts/dem_reference_data.sh wp/ps1.0   # one run of the work-precision set (wp/*, ~5-60 min each)
#   bash scripts/dem_reference_data.sh ip/N1      # the initial penetration side by side (ip/*, bench/dem_skip.toml)
#   bash scripts/dem_reference_data.sh se/N1      # the shaft expansion alone (se/*, the compact cycle's scene)
#   bash scripts/dem_reference_data.sh seeds/N15_s2  # another packing at 1/6 or 15 g (seeds/*)
# Needs a built tool (scripts/main.sh builds it); BURROW=path/to/burrow and THREADS=n override.
set -euo pipefail
cd "$(dirname "$0")/.."
BURROW=${BURROW:-build/src/cli/burrow}
THREADS=${THREADS:-1}
[ -x "$BURROW" ] || { echo "dem_reference_data: $BURROW not found: build first (bash scripts/main.sh)" >&2; exit 2; }

# the compaction of each gravity (docs/dem_cycle.md): the grains' stiffness while the probe moves
# follows the forces (~N) so that overlaps stay under dem.max_overlap; 1/6 g: softer (larger time
# step), 15 g: stiffer bed (else refused: > 1 % static overlap) and probe stages
declare -A SETS=(
  [N1_6]="--set gravity.N=1/6 --set dem.probe_stiffness_scale=0.02"
  [N1]="--set gravity.N=1"
  [N15]="--set gravity.N=15 --set dem.stiffness_scale=0.012 --set dem.probe_stiffness_scale=0.4"
  # 1 g with the 15 g run's stiffness while the probe moves: what the stiffness choice does to the forces
  [N1_G0.4]="--set gravity.N=1 --set dem.probe_stiffness_scale=0.4"
  # the work-precision set (bench/work_precision_engines.py): N1 at other resolutions and
  # skip options; wp/ps0.64 (twice as many grains) is the finest, wp/seed2 gives the packing noise
  [wp/default]="--set gravity.N=1"
  [wp/ps0.64]="--set gravity.N=1 --set dem.particle_scale=0.64"
  [wp/ps1.0]="--set gravity.N=1 --set dem.particle_scale=1.0"
  [wp/ps1.2]="--set gravity.N=1 --set dem.particle_scale=1.2"
  [wp/dt0.1]="--set gravity.N=1 --set dem.time_step_safety=0.1"
  [wp/dt0.4]="--set gravity.N=1 --set dem.time_step_safety=0.4"
  [wp/dt0.3]="--set gravity.N=1 --set dem.time_step_safety=0.3"
  [wp/freeze24]="--set gravity.N=1 --set dem.freeze_distance=0.024"
  [wp/seed2]="--set gravity.N=1 --set dem.seed=2"
  [wp/seed3]="--set gravity.N=1 --set dem.seed=3"
  [wp/seed4]="--set gravity.N=1 --set dem.seed=4"
  # the initial penetration alone (side by side with the ROM's IP forces): the skip
  # benchmark's scene (a 12 mm cone pushed 25 mm at 0.4 m/s, ~3,200 grains), 1/6, 1 and 15 g
  [ip/N1_6]="--stage ip --set gravity.N=1/6"
  [ip/N1]="--stage ip --set gravity.N=1"
  [ip/N15]="--stage ip --set gravity.N=15 --set dem.stiffness_scale=0.012"
  # the shaft expansion alone: the compact cycle's scene and set-up per gravity, to the
  # end of SE (the peak test, then SE's force increments)
  [se/N1_6]="--stage se --set gravity.N=1/6 --set dem.probe_stiffness_scale=0.02"
  [se/N1]="--stage se --set gravity.N=1"
  [se/N15]="--stage se --set gravity.N=15 --set dem.stiffness_scale=0.012 --set dem.probe_stiffness_scale=0.4"
  # more packings of the compact cycle at 1/6 and 15 g (1 g: wp/seed2-4), for the ensemble means
  [seeds/N1_6_s2]="--set gravity.N=1/6 --set dem.probe_stiffness_scale=0.02 --set dem.seed=2"
  [seeds/N1_6_s3]="--set gravity.N=1/6 --set dem.probe_stiffness_scale=0.02 --set dem.seed=3"
  [seeds/N15_s2]="--set gravity.N=15 --set dem.stiffness_scale=0.012 --set dem.probe_stiffness_scale=0.4 --set dem.seed=2"
  [seeds/N15_s3]="--set gravity.N=15 --set dem.stiffness_scale=0.012 --set dem.probe_stiffness_scale=0.4 --set dem.seed=3"
)
# the scene of a run: the IP set runs bench/dem_skip.toml, the others the compact cycle
scene_of() { case $1 in ip/*) echo bench/dem_skip.toml ;; *) echo scenes/dem_cycle.toml ;; esac; }
stage_of() { case $1 in ip/* | se/*) echo "" ;; *) echo "--stage cycle" ;; esac; }

run() {
  local tag=$1 out=data/dem/$1 tmp=data/dem/$(dirname "$1")/.$(basename "$1").partial
  rm -rf "$tmp" && mkdir -p "$tmp"
  local scene
  scene=$(scene_of "$tag")
  local cmd="$BURROW dem $scene $(stage_of "$tag") --threads $THREADS ${SETS[$tag]} --out $tmp --no-plots"
  echo "dem_reference_data: $tag: $cmd" >&2
  local t0 rc=0 commit
  commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
  [ -z "$(git status --porcelain -- src dem_reference scenes 2>/dev/null)" ] || commit="$commit+uncommitted"
  t0=$(date +%s%N)
  OMP_WAIT_POLICY=passive $cmd > "$tmp/stdout.txt" 2> >(tr '\r' '\n' | grep -v '^  cycle:' > "$tmp/stderr.txt") || rc=$?
  local wall
  wall=$(( ($(date +%s%N) - t0) / 1000000 ))e-3
  rm -rf "$tmp/vtk"
  python3 - "$tmp" "$cmd" "$wall" "$rc" "$("$BURROW" --version 2>/dev/null || echo unknown)" \
    "$commit" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" "$scene" <<'PY'
import json, os, sys, datetime
d, cmd, wall, rc, ver, commit, nproc, load, scene = sys.argv[1:]
json.dump({"scene": scene, "command": cmd, "exit_code": int(rc), "wall_time_s": float(wall),
           "burrow_version": ver, "git_commit": commit, "date_utc": datetime.datetime.utcnow().isoformat() + "Z",
           "machine": {"cores": int(nproc), "load_average_at_end": load},
           "files": sorted(os.listdir(d)) + ["provenance.json"]},
          open(d + "/provenance.json", "w"), indent=2)
PY
  rm -rf "$out" && mv "$tmp" "$out"   # a finished run replaces the old one whole
  echo "dem_reference_data: $tag: exit $rc, ${wall} s -> $out" >&2
}

tags=("$@")
[ ${#tags[@]} -gt 0 ] || tags=(N1_6 N1 N15)
for t in "${tags[@]}"; do
  [ -n "${SETS[$t]:-}" ] || { echo "dem_reference_data: unknown run '$t' (one of: ${!SETS[*]})" >&2; exit 2; }
  run "$t"
done
