#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs case A and case B of the paper into
# runs/, and writes the comparison report reports/comparison.md from them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
threads=$(nproc)
for c in a b; do
  ./build/lib/rockdem run cases/case_$c.toml --out runs/case_$c --threads "$threads" --force
done
if [ -f reports/make_report.py ]; then
  /usr/bin/python3 reports/make_report.py --runs runs --out reports
fi
