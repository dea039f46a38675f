#!/usr/bin/env bash
# scripts/dem_reference_set.sh keeps an unfinished member across machines: a member stopped with its
# checkpoint is saved (--save) with the packings' deposited assemblies, then on a machine without
# out/ or the bed cache the next run restores both, resumes from the checkpoint (--resume, the same
# bytes), and, once the member finishes, moves it to the data folder and removes the saved copy.
# The tool is a stub that plays `burrow dem`.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export BURROW_REFERENCE_DATA=$tmp/data BURROW_REFERENCE_WORK=$tmp/work BURROW_CACHE_DIR=$tmp/cache
export BURROW=$tmp/burrow JOBS=1
fail() { echo "FAIL: $*" >&2; exit 1; }
cat > "$BURROW" <<'STUB'
#!/usr/bin/env bash
[ "$1" = --version ] && { echo stub; exit 0; }
out="" resume=0
while [ $# -gt 0 ]; do case $1 in --out) out=$2; shift ;; --resume) resume=1 ;; esac; shift; done
case $STUB_MODE in
  stop) printf 'state-0123' > "$out/checkpoint_cycle.bed"; exit 130 ;;  # interrupted after a checkpoint
  stop_in_bed) printf 'bed-state' > "$out/checkpoint.bed"; exit 130 ;;   # interrupted before the cycle
  finish)
    [ $resume = 1 ] || { echo "stub: not resumed" >&2; exit 9; }
    [ "$(cat "$out/checkpoint_cycle.bed")" = state-0123 ] || { echo "stub: other checkpoint" >&2; exit 8; }
    echo '{"status": "ok"}' > "$out/summary.json"; exit 0 ;;
esac
STUB
chmod +x "$BURROW"
run() { STUB_MODE=$1 bash "$repo/scripts/dem_reference_set.sh" "${@:2}" 2> "$tmp/log" || { cat "$tmp/log" >&2; fail "the script failed"; }; }

# a session: the member stops with its checkpoint; the cache holds an assembly and an equilibrated bed
run stop N1/s2
[ -f "$tmp/work/N1/s2/checkpoint_cycle.bed" ] || fail "no checkpoint after the stop"
mkdir -p "$tmp/cache"
printf 'assembly' > "$tmp/cache/aaaa.bed"
printf 'equilibrated' > "$tmp/cache/bbbb.bed" && echo '{}' > "$tmp/cache/bbbb.json"
run stop --save
[ ! -e "$tmp/data/unfinished/cache" ] || fail "a cache snapshot, though the member has its cycle checkpoint"
# a member stopped before its cycle checkpoint needs the cache's equilibrated and installed beds
run stop_in_bed N15/s3
run stop --save
[ "$(gunzip -c "$tmp/data/unfinished/cache/bbbb.bed.gz")" = equilibrated ] || fail "no cache snapshot for N15/s3"
saved=$tmp/data/unfinished/N1/s2
[ "$(gunzip -c "$saved/checkpoint_cycle.bed.gz")" = state-0123 ] || fail "the saved checkpoint is not the member's"
[ -f "$saved/provenance.json" ] || fail "no provenance saved"
[ "$(gunzip -c "$tmp/data/assemblies/aaaa.bed.gz")" = assembly ] || fail "the assembly was not saved"
[ ! -e "$tmp/data/assemblies/bbbb.bed.gz" ] || fail "an equilibrated bed was saved as an assembly"

# a new machine: no work folder, no cache; the saved member is the first a run takes
rm -rf "$tmp/work" "$tmp/cache"
# the listings are read whole before they are searched: a reader that stops early (grep -q, head)
# would end the script with SIGPIPE, which pipefail reports as a failure
listing=$(STUB_MODE=stop bash "$repo/scripts/dem_reference_set.sh" --list) || fail "--list failed"
grep -q "^N1/s2 *saved unfinished" <<< "$listing" || fail "--list does not show the saved member"
order=$(STUB_MODE=stop bash "$repo/scripts/dem_reference_set.sh" --next 2>/dev/null) || fail "--next failed"
[ "$(head -2 <<< "$order" | tr '\n' ' ')" = "N1/s2 N15/s3 " ] || fail "the saved members are not the first to run"
[ ! -e "$tmp/cache" ] || fail "--next restored the assemblies (it only lists)"
run finish N1/s2
[ -f "$tmp/data/N1/s2/summary.json" ] || fail "the resumed member did not finish into the data folder"
[ ! -e "$saved" ] || fail "the saved copy of a finished member is still there"
[ "$(cat "$tmp/cache/aaaa.bed")" = assembly ] || fail "the assembly was not restored into the cache"
[ "$(cat "$tmp/cache/bbbb.bed")" = equilibrated ] && [ -f "$tmp/cache/bbbb.json" ] ||
  fail "the cache snapshot was not restored"
[ -d "$tmp/data/unfinished/N15/s3" ] || fail "the other saved member was lost"
python3 - "$tmp/data/N1/s2/provenance.json" <<'PY' || fail "the provenance does not hold both sessions"
import json, sys
p = json.load(open(sys.argv[1]))
assert [s["exit_code"] for s in p["sessions"]] == [130, 0], p["sessions"]
assert "--resume" in p["sessions"][1]["command"], p["sessions"][1]["command"]
PY
echo "dem_reference_set_test: ok"
