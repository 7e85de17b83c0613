#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/) and runs each for
# FUZZ_SECONDS (default 30) from its seed corpus in fuzz/corpus/<name>/.
# Exits non-zero when a fuzzer finds a crash, leak, timeout or sanitizer error;
# the reproducer is left in build-fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ_SECONDS="${FUZZ_SECONDS:-30}"
BUILD="${FUZZ_BUILD_DIR:-build-fuzz}"
JOBS="${JOBS:-$(nproc)}"

# Every library is built with coverage instrumentation (fuzzer-no-link) and
# the sanitizers, so the fuzzers see inside the readers, not only their own file.
CC=clang CXX=clang++ cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  -DTAKEOFF_FUZZ=ON -DTAKEOFF_BUILD_TESTS=OFF -DTAKEOFF_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j "$JOBS" --target fuzzers

mkdir -p "$BUILD/findings"
status=0
for name in camera_json analysis_json; do
  seeds="fuzz/corpus/${name%_json}"  # committed seeds, never modified
  corpus="$BUILD/corpus/$name"       # grows as the fuzzer runs
  mkdir -p "$corpus"
  echo "== ${name}_fuzzer for ${FUZZ_SECONDS} s"
  if ! "$BUILD/fuzz/${name}_fuzzer" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$BUILD/findings/${name}-" \
      "$corpus" "$seeds" 2>"$BUILD/findings/${name}.log"; then
    echo "${name}_fuzzer FOUND A PROBLEM; see $BUILD/findings/${name}.log" >&2
    tail -n 40 "$BUILD/findings/${name}.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|Done" "$BUILD/findings/${name}.log" | tail -n 2
  fi
done
exit "$status"
