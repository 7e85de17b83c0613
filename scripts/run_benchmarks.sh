#!/usr/bin/env bash
# Runs every Google Benchmark program of the Release build and prints its table.
# Usage: scripts/run_benchmarks.sh [build-dir]   (default: build)
set -euo pipefail
build=${1:-build}
shopt -s nullglob
echo "machine: $(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
for b in "$build"/bench/*_benchmark; do
  echo "== $(basename "$b")"
  "$b" --benchmark_min_time=0.2
done
