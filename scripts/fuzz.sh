#!/usr/bin/env bash
# Fuzzes burrow's input readers with libFuzzer (clang), ASan and UBSan: builds the fuzz/ targets
# into ./build-fuzz and runs each for a bounded time. A crash, sanitizer report, escaping exception
# other than InputError, failed property check or hang (> 10 s on one input) stops that target and
# leaves the input in build-fuzz/artifacts/<target>/; turn it into a test in tests/common/
# (docs/hardening.md). The corpus grows in build-fuzz/corpus/<target>/ across runs.
# Usage: bash scripts/fuzz.sh [seconds per target, default 60] [target ...]
#        targets: fuzz_scene fuzz_summary fuzz_gravity fuzz_dataset fuzz_specs (default: all)
# Needs clang and libclang-rt-14-dev (installed here when missing, as root).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_scene fuzz_summary fuzz_gravity fuzz_dataset fuzz_specs)

bash scripts/install-deps.sh
need=()
command -v clang++ >/dev/null || need+=(clang)
dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed" || need+=(libclang-rt-14-dev)
if [ ${#need[@]} -gt 0 ]; then
  echo "fuzz: installing ${need[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q && apt-get install -y -q --no-install-recommends "${need[@]}"
fi

build=${BURROW_FUZZ_DIR:-build-fuzz}
start=$SECONDS
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DBURROW_SANITIZE=ON -DBURROW_FUZZ=ON -DBURROW_BUILD_TESTS=OFF -DBURROW_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
echo "fuzz: build $((SECONDS - start)) s" >&2

# seed corpora: the repository's own inputs plus fuzz/seeds/<target>/
seeds() {
  case $1 in
    fuzz_scene) echo scenes/paper.toml data/calibrated/wang2024.toml fuzz/seeds/scene/* ;;
    fuzz_summary) echo fuzz/seeds/summary/* ;;
    fuzz_gravity) echo fuzz/seeds/gravity/* ;;
    fuzz_dataset) echo data/wang2024.json fuzz/seeds/dataset/* ;;
    fuzz_specs) echo scenes/sweep_*.toml calibration/*.toml fuzz/seeds/specs/* ;;
  esac
}
dict() {
  case $1 in
    fuzz_scene | fuzz_specs) echo fuzz/toml.dict ;;
    fuzz_summary | fuzz_dataset) echo fuzz/json.dict ;;
  esac
}

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
failed=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" artifacts="$build/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  cp -n $(seeds "$t") "$corpus"/ 2>/dev/null || true
  d=$(dict "$t")
  echo "fuzz: $t for $seconds s" >&2
  status=0
  "$build/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" ${d:+-dict=$d} "$corpus" \
    >"$build/$t.log" 2>&1 || status=$?
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$build/$t.log" >&2 || true
  if [ $status -ne 0 ]; then
    failed+=("$t")
    echo "fuzz: $t FAILED (status $status); log $build/$t.log, input in $artifacts/" >&2
    grep -E -m 20 "ERROR|runtime error|fuzz check failed|terminate|what\(\)|Test unit written|^    #[0-9] " "$build/$t.log" >&2 || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failures in ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: all ${#targets[@]} targets ran $seconds s each without a finding ($((SECONDS - start)) s in all)" >&2
