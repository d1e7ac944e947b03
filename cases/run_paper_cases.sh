#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs case A and case B of the paper into
# runs/, and writes the comparison report reports/comparison.md from them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
# A and B side by side, half the cores each: two runs share a machine better than two threads
# share one run (on a 2-core machine ~1.7x against ~1.1x); the bits do not depend on it.
# Progress lines come from case A only.
threads=$(( $(nproc) / 2 )); [ "$threads" -ge 1 ] || threads=1
./build/lib/rockdem run cases/case_a.toml --out runs/case_a --threads "$threads" --force & a=$!
./build/lib/rockdem run cases/case_b.toml --out runs/case_b --threads "$threads" --force --quiet & b=$!
wait "$a"
wait "$b"
if [ -f reports/make_report.py ]; then
  /usr/bin/python3 reports/make_report.py --runs runs --out reports
fi
