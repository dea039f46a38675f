#!/usr/bin/env bash
# Two rom_bench builds timed in one run, alternated run by run so that both see the same load
# (the development machine is shared: CPU times of back-to-back runs drifted by up to 40 %).
# Usage: bench/rom_bench_ab.sh OLD_ROM_BENCH NEW_ROM_BENCH [PAIRS=25] [FILTER=BM_Cycle]
# Prints per benchmark the CPU and wall medians of each build and the median of the paired
# new/old CPU ratios (the number to trust on a busy machine).
set -euo pipefail
old=$1 new=$2 pairs=${3:-25} filter=${4:-BM_Cycle}
out=$(mktemp -d)
uptime
for i in $(seq -w 1 "$pairs"); do
  for v in old new; do
    exe=$old; [ "$v" = new ] && exe=$new
    "$exe" --benchmark_filter="$filter" --benchmark_min_time=0.3 --benchmark_out="$out/${v}_$i.json" \
      --benchmark_out_format=json >/dev/null 2>&1
  done
done
uptime
python3 - "$out" <<'PY'
import collections, glob, json, statistics, sys
res = collections.defaultdict(lambda: collections.defaultdict(dict))
for f in glob.glob(sys.argv[1] + '/*_*.json'):
    v, i = f.split('/')[-1][:-5].split('_')
    for b in json.load(open(f))['benchmarks']:
        res[b['run_name']][v][i] = (b['cpu_time'], b['real_time'], b['time_unit'])
for name, d in res.items():
    keys = sorted(set(d['old']) & set(d['new']))
    med = lambda v, k: statistics.median(d[v][i][k] for i in keys)
    ratio = statistics.median(d['new'][i][0] / d['old'][i][0] for i in keys)
    print('%-20s pairs %d  CPU old %8.1f new %8.1f %s  wall old %8.1f new %8.1f  new/old CPU (paired median) %.3f'
          % (name, len(keys), med('old', 0), med('new', 0), d['old'][keys[0]][2], med('old', 1), med('new', 1), ratio))
PY
rm -rf "$out"
