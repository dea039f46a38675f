#!/usr/bin/env bash
# The README's test command: installs dependencies, builds, runs the whole test suite with CTest,
# then the sanitizer stage: the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer
# in build-asan (scripts/test-sanitize.sh, docs/hardening.md). BURROW_SKIP_SANITIZE=1 skips the
# sanitizer stage for a quick local run; CI always runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir "${BURROW_BUILD_DIR:-build}" --output-on-failure -j"$(nproc)" --timeout 600
bash scripts/test-sanitize.sh
