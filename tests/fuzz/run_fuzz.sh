#!/usr/bin/env bash
# Builds the case-file fuzzer with clang (libFuzzer + AddressSanitizer + UBSan), replays the
# regression corpus (inputs that once crashed or were rejected wrongly), then fuzzes for a
# bounded time from the case files as seeds. New crashes land in $OUT/crash-*: turn each into
# a file in tests/fuzz/regressions/ and fix the parser.
# Usage: run_fuzz.sh OUT_DIR [SECONDS] [SEED RUNS]
# With SEED and RUNS the run is reproducible: the same inputs every time (ctest does this, so
# CI does not change from run to run); with SECONDS alone, each run explores afresh.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=$1
secs=${2:-30}
seed=${3:-0}
limit=(-max_total_time="$secs")
[ -n "${4:-}" ] && limit=(-runs="$4")
mkdir -p "$out/corpus"
clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I "$root/lib" "$here/fuzz_case_file.cpp" "$root/lib/src/io/case_file.cpp" -o "$out/fuzz_case_file"
cp "$root"/cases/case_*.toml "$root"/cases/sweep.toml "$out/corpus/"
# replay: each regression input must pass cleanly
"$out/fuzz_case_file" -runs=0 "$here/regressions"
# bounded fuzzing from the seeds; -max_len covers the case files (~2 kB) with room to grow
cd "$out"
./fuzz_case_file -seed="$seed" "${limit[@]}" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 corpus "$here/regressions"
