#!/usr/bin/env bash
# The DEM reference set (docs/dem_reference.md): the study's cycle in scenes/dem_reference.toml,
# ensembles of packings at five gravities, the scaled probes and the checks of the set-up.
#   bash scripts/dem_reference_set.sh               # every member not yet in data/dem/reference/
#   bash scripts/dem_reference_set.sh N1/s1 N15/s2  # these members (a finished one is run again)
#   bash scripts/dem_reference_set.sh --list        # the members, in schedule order, and their state
#   bash scripts/dem_reference_set.sh --next        # the members a run would take, in the order it would
#                                                   # (a running member's latest status: <run>/progress.txt)
#   bash scripts/dem_reference_set.sh --save        # after stopping the runs (SIGTERM to `burrow dem`):
#                                                   # the unfinished members' checkpoints and the packings'
#                                                   # assemblies into the repository, to commit
# Machines do not keep out/ or the cache from one session to the next: --save puts each unfinished
# member (its checkpoint, gzipped, with its provenance and logs) in data/dem/reference/unfinished/
# <tag>/ and each packing's deposited 1 g assembly (1-2 core-hours to make) in data/dem/reference/
# assemblies/ (and, while a saved member has no cycle checkpoint yet, the cache's equilibrated and
# installed beds in data/dem/reference/unfinished/cache/). A run restores them when out/ or the cache
# lacks them; a finished member's unfinished copy is removed. A finished member whose folder holds superseded.md (the rules changed since it
# ran: the file says how) runs again, and its new run replaces the folder.
# A member runs in out/reference_runs/<tag>/ and, once finished, moves whole to
# data/dem/reference/<tag>/: summary.json, timeseries.csv, peak_test.csv, bed_report.json,
# stress_profile.csv, scene.toml, provenance.json (command, commit, the binary's SHA-256, wall time
# over all its sessions, machine), stdout.txt, stderr.txt. An interrupted member (Ctrl-C, the end
# of a session, a crash after a checkpoint) resumes from its last checkpoint (bit for bit) the next
# time the script runs it.
# Runs JOBS members at a time with THREADS threads each (default 2 x 1); BURROW=path/to/burrow
# overrides the tool (build first: bash scripts/main.sh). The packings' assemblies are prepared
# once under 1 g and cached (BURROW_CACHE_DIR, default ~/.cache/burrow/beds): the members of one
# packing share it. Cost: a member is 1-3 core-hours, an assembly about 1.5 core-hours.
set -euo pipefail
cd "$(dirname "$0")/.."
BURROW=${BURROW:-build/src/cli/burrow}
THREADS=${THREADS:-1}
JOBS=${JOBS:-2}
SCENE=scenes/dem_reference.toml
DATA=${BURROW_REFERENCE_DATA:-data/dem/reference}   # (the two overrides: for the script's test)
WORK=${BURROW_REFERENCE_WORK:-out/reference_runs}
SAVED=$DATA/unfinished
ASSEMBLIES=$DATA/assemblies
CACHE=${BURROW_CACHE_DIR:-$HOME/.cache/burrow/beds}
[ -x "$BURROW" ] || { echo "dem_reference_set: $BURROW not found: build first (bash scripts/main.sh)" >&2; exit 2; }

# tag -> arguments; the order is the schedule (the held-out and check members after the ensembles)
declare -A ARGS
ORDER=()
add() { ARGS[$1]=$2; ORDER+=("$1"); }
gravity_of() { case $1 in N1_6) echo 1/6 ;; N1_3) echo 1/3 ;; N1) echo 1 ;; N5) echo 5 ;; N15) echo 15 ;; esac; }
# the probe's diameters (cone and shaft) scaled by k, its lengths kept (the bed's depth holds it)
probe_scaled() {
  python3 -c "
import sys; k = float(sys.argv[1])
print('--set probe.cone_diameter=%.6g --set probe.shaft_diameter=%.6g' % (0.0356 * k, 0.0374 * k))" "$1"
}
# the ensembles: four packings at 1/6, 1 and 15 g, two at 1/3 and 5 g (the ROM's held-out gravities);
# the far-field freezing check early (two packings at 1 g, against the ensemble's): adopted, it makes
# every later member cheaper
freeze() { add "N1/freeze50_s$1" "--set gravity.N=1 --set dem.seed=$1 --set dem.freeze_distance=0.05"; }
for s in 1 2 3 4; do
  for n in N1 N15 N1_6; do add "$n/s$s" "--set gravity.N=$(gravity_of $n) --set dem.seed=$s"; done
  [ $s -le 2 ] && freeze $s
done
for s in 1 2; do
  for n in N1_3 N5; do add "$n/s$s" "--set gravity.N=$(gravity_of $n) --set dem.seed=$s"; done
done
# the probe's diameter scaled to 0.75 x and 1.5 x (the ROM's held-out geometry), two packings at 1 and 1/6 g;
# the 1.5 x probe in a 0.54 m chamber (10 of its diameters; the same zones, the coarsest out to 270 mm)
wide_for() { [ "$1" = 1.5 ] && echo "--set chamber.diameter=0.54 --set dem.zone_radii=[0.1667,0.2593,0.3704,0.5,1.0]"; true; }
for k in 0.75 1.5; do
  for n in N1 N1_6; do
    for s in 1 2; do add "$n/d${k}_s$s" "--set gravity.N=$(gravity_of $n) --set dem.seed=$s $(probe_scaled $k) $(wide_for $k)"; done
  done
done

# the checks of the set-up at 1 g, each against the 1 g ensemble: far-field freezing (grains farther
# than 50 mm from the probe and at rest frozen), a 0.5 m chamber (the same zones, the coarsest out to
# 250 mm), the study's installation (the 0.4 m/s IP instead of wished in place)
for s in 1 2 3 4; do
  [ $s -gt 2 ] && freeze $s
  add "N1/wide0.5_s$s" "--set gravity.N=1 --set dem.seed=$s --set chamber.diameter=0.5 --set dem.zone_radii=[0.18,0.28,0.4,0.54,1.0]"
done
for s in 1 2; do add "N1/ip_s$s" "--set gravity.N=1 --set dem.seed=$s --set ip.install=ip"; done
# the assembly deposited with G x 0.4 and taken to equilibrium with G x 1 (1.6x fewer deposition
# steps; the element tests say it is not the same soil: docs/soil_tests.md)
add "N1/prepG0.4_s1" "--set gravity.N=1 --set dem.seed=1 --set dem.prepare_stiffness_scale=0.4"
# the first members, run with G x 0.4 (the set's stiffness until it was measured too soft at 15 g):
# the tilting cone with the steady peak test, the peak test to ER_S 0.25 whatever its force (every
# target from a force still rising), and the other reading of the study's oscillation, the whole
# cone translated sideways (probe.cone_motion)
G04="--set gravity.N=1 --set dem.seed=1 --set dem.stiffness_scale=0.4"
add "N1/G0.4_s1" "$G04"
add "N1/G0.4_peak0.25_s1" "$G04 --set dem.peak_expansion=0.25 --set dem.peak_steady_rise=0"
add "N1/G0.4_translate_s1" "$G04 --set probe.cone_motion=translate"

list() {
  for t in "${ORDER[@]}"; do
    local state="to run"
    [ -d "$SAVED/$t" ] && state="saved unfinished ($SAVED/$t)"
    [ -d "$WORK/$t" ] && state="started ($(ls "$WORK/$t" | grep -c checkpoint || true) checkpoint files)"
    [ -f "$WORK/$t/progress.txt" ] && state="$state, at:$(cut -c9-70 "$WORK/$t/progress.txt")"
    [ -f "$DATA/$t/summary.json" ] && state="done: $(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$DATA/$t/summary.json")"
    [ -f "$DATA/$t/superseded.md" ] && state="superseded, to run again${state#done}"
    printf '%-16s %-24s %s\n' "$t" "$state" "${ARGS[$t]}"
  done
}

# the unfinished members and the packings' assemblies into the repository (checkpoints gzipped)
save() {
  local n=0 f tag
  for f in "$WORK"/*/*/checkpoint*.bed; do
    [ -f "$f" ] || continue
    tag=${f#"$WORK"/}; tag=${tag%/*}
    rm -rf "${SAVED:?}/$tag" && mkdir -p "$SAVED/$tag"
    for g in "$WORK/$tag"/*; do
      case $g in
        *.bed) gzip -c "$g" > "$SAVED/$tag/$(basename "$g").gz" ;;
        *) [ -f "$g" ] && cp "$g" "$SAVED/$tag/" ;;
      esac
    done
    echo "dem_reference_set: saved $tag ($(du -sh "$SAVED/$tag" | cut -f1)) in $SAVED/$tag" >&2
    n=$((n + 1))
  done
  # an unfinished member without its cycle's checkpoint (stopped before or in the peak test) starts
  # again from the cache's equilibrated and installed beds: their snapshot, replaced at every save
  rm -rf "${SAVED:?}/cache"
  local need=0
  for f in "$SAVED"/*/*; do
    [ -d "$f" ] && [ ! -f "$f/checkpoint_cycle.bed.gz" ] && need=1
  done
  if [ $need = 1 ]; then
    mkdir -p "$SAVED/cache"
    for f in "$CACHE"/*.json; do
      [ -f "$f" ] && [ -f "${f%.json}.bed" ] || continue
      gzip -c "${f%.json}.bed" > "$SAVED/cache/$(basename "${f%.json}").bed.gz"
      cp "$f" "$SAVED/cache/"
    done
    echo "dem_reference_set: saved the cache's equilibrated and installed beds in $SAVED/cache" >&2
  fi
  # a deposited assembly is a cached bed without an equilibration record (<key>.json)
  mkdir -p "$ASSEMBLIES"
  for f in "$CACHE"/*.bed; do
    [ -f "$f" ] && [ ! -f "${f%.bed}.json" ] || continue
    [ -f "$ASSEMBLIES/$(basename "$f").gz" ] && continue
    gzip -c "$f" > "$ASSEMBLIES/$(basename "$f").gz"
    echo "dem_reference_set: saved the assembly $(basename "$f") in $ASSEMBLIES" >&2
  done
  echo "dem_reference_set: $n unfinished members saved; commit $SAVED and $ASSEMBLIES" >&2
}

# the saved assemblies (and the unfinished members' cache snapshot) into the cache, where it lacks them
restore_assemblies() {
  local f
  mkdir -p "$CACHE"
  for f in "$ASSEMBLIES"/*.bed.gz "$SAVED"/cache/*.bed.gz; do
    [ -f "$f" ] || continue
    [ -f "$CACHE/$(basename "${f%.gz}")" ] || gunzip -c "$f" > "$CACHE/$(basename "${f%.gz}")"
  done
  for f in "$SAVED"/cache/*.json; do [ -f "$f" ] && cp -n "$f" "$CACHE/"; done
  true
}

run() {
  local tag=$1 out=$DATA/$1 tmp=$WORK/$1
  # a member saved unfinished by another session continues from its saved checkpoint
  if [ -d "$SAVED/$tag" ] && ! ls "$tmp"/checkpoint*.bed > /dev/null 2>&1; then
    mkdir -p "$tmp"
    for g in "$SAVED/$tag"/*; do
      case $g in
        *.bed.gz) gunzip -c "$g" > "$tmp/$(basename "${g%.gz}")" ;;
        *) cp "$g" "$tmp/" ;;
      esac
    done
    echo "dem_reference_set: $tag: restored from $SAVED/$tag" >&2
  fi
  mkdir -p "$tmp"
  local resume=""
  ls "$tmp"/checkpoint*.bed > /dev/null 2>&1 && resume="--resume"
  local cmd="$BURROW dem $SCENE --stage cycle ${ARGS[$tag]} --threads $THREADS --out $tmp --no-plots $resume"
  echo "dem_reference_set: $tag: $cmd" >&2
  local t0 rc=0 commit
  commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
  [ -z "$(git status --porcelain -- src dem_reference scenes 2>/dev/null)" ] || commit="$commit+uncommitted"
  t0=$(date +%s%N)
  # the cycle's status lines go to progress.txt (the latest one only), everything else to stderr.txt
  # (unbuffered: a buffered tr or awk in the pipe holds the progress lines back for minutes)
  OMP_WAIT_POLICY=passive $cmd > "$tmp/stdout.txt" 2>> >(stdbuf -o0 tr '\r' '\n' | awk -W interactive -v p="$tmp/progress.txt" \
    '/^  cycle:/ { print > p; close(p); next } { print; fflush() }' >> "$tmp/stderr.txt") || rc=$?
  local wall
  wall=$(awk -v a="$t0" -v b="$(date +%s%N)" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')
  # every session's command and wall time, in order
  python3 - "$tmp" "$cmd" "$wall" "$rc" "$("$BURROW" --version 2>/dev/null || echo unknown)" \
    "$commit" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" "$SCENE" "$(sha256sum "$BURROW" | cut -d' ' -f1)" <<'PY'
import json, os, sys, datetime
d, cmd, wall, rc, ver, commit, nproc, load, scene, sha = sys.argv[1:]
path = d + "/provenance.json"
prov = json.load(open(path)) if os.path.exists(path) else {"scene": scene, "sessions": []}
prov["sessions"].append({"command": cmd, "exit_code": int(rc), "wall_time_s": float(wall), "burrow_version": ver,
                         "git_commit": commit, "binary_sha256": sha,
                         "date_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(),
                         "machine": {"cores": int(nproc), "load_average_at_end": load}})
prov["wall_time_s"] = sum(s["wall_time_s"] for s in prov["sessions"])
prov["exit_code"] = int(rc)
json.dump(prov, open(path, "w"), indent=2)
PY
  # 130: interrupted, resumable: the member stays in $WORK for the next run of the script
  if [ "$rc" = 130 ]; then echo "dem_reference_set: $tag: interrupted, resumes next time" >&2; return 0; fi
  rm -f "$tmp"/checkpoint*.bed
  rm -rf "$tmp/vtk" "${SAVED:?}/$tag"
  rm -rf "$out" && mkdir -p "$(dirname "$out")" && mv "$tmp" "$out"   # a finished member replaces the old one whole
  echo "dem_reference_set: $tag: exit $rc, ${wall} s -> $out" >&2
}

next=0
case "${1:-}" in
  --list) list; exit 0 ;;
  --next) next=1; shift ;;
  --save) save; exit 0 ;;
  --run-one) run "$2"; exit 0 ;;
esac
todo=()
if [ $# -gt 0 ]; then
  # the named members, in the order given (finished ones are run again)
  for t in "$@"; do
    [ -n "${ARGS[$t]:-}" ] || { echo "dem_reference_set: unknown member '$t' (see --list)" >&2; exit 2; }
    todo+=("$t")
  done
else
  # (a member whose rules changed since it ran has a superseded.md: it runs again); the members
  # stopped with a checkpoint, here or saved by --save, first: they continue where they stopped
  later=()
  for t in "${ORDER[@]}"; do
    [ -f "$DATA/$t/summary.json" ] && [ ! -f "$DATA/$t/superseded.md" ] && continue
    if [ -d "$SAVED/$t" ] || ls "$WORK/$t"/checkpoint*.bed > /dev/null 2>&1; then todo+=("$t"); else later+=("$t"); fi
  done
  todo+=(${later[@]+"${later[@]}"})
  echo "dem_reference_set: ${#todo[@]} of ${#ORDER[@]} members to run" >&2
fi
if [ $next = 1 ]; then printf '%s\n' ${todo[@]+"${todo[@]}"}; exit 0; fi
restore_assemblies
[ ${#todo[@]} -eq 0 ] || printf '%s\n' "${todo[@]}" | xargs -P "$JOBS" -I{} bash "$0" --run-one {}
