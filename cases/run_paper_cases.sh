#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the verification cases and the paper's
# case A and case B into runs/, and writes the comparison report into runs/report/
# (comparison.md and .html, figures/): whether the paper is reproduced, claim by claim and
# under which reading (the readings' and the element-size family's committed small data),
# the headline numbers, figures in the manner of the paper's Figs. 2-8 staged by each run's
# own fracture, and the verification appendix.
#
#   bash cases/run_paper_cases.sh          # the main job
#   bash cases/run_paper_cases.sh --full   # also the rotation readings over ten weak-bond draws and
#                                          # the ambiguity sweep, and the complete report into
#                                          # reports/ (committed, with the runs' small data)
set -euo pipefail
cd "$(dirname "$0")/.."
full=0
case "${1:-}" in
  "") ;;
  --full) full=1 ;;
  -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
  *) echo "run_paper_cases.sh: unknown option $1 (--full, --help)" >&2; exit 2 ;;
esac
bash tests/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
# the verification cases: their summary is a section of the report
(cd build && ctest -L verification -j "$(nproc)" --output-on-failure)
# A and B side by side, half the cores each: two runs share a machine better than two threads
# share one run (on a 2-core machine ~1.7x against ~1.1x); the bits do not depend on it.
# Progress lines come from case A only.
threads=$(( $(nproc) / 2 )); [ "$threads" -ge 1 ] || threads=1
./build/lib/rockdem run cases/case_a.toml --out runs/case_a --threads "$threads" --force & a=$!
./build/lib/rockdem run cases/case_b.toml --out runs/case_b --threads "$threads" --force --quiet & b=$!
wait "$a"
wait "$b"
out=runs/report
if [ "$full" = 1 ]; then
  /usr/bin/python3 cases/run_sweep.py --sweep cases/readings.toml --no-report
  /usr/bin/python3 cases/run_sweep.py --no-report
  out=reports
fi
update=(); [ "$full" = 1 ] && update=(--update-readings --update-sweep)
/usr/bin/python3 reports/make_report.py --runs runs --out "$out" --verification build/verification "${update[@]}"
echo "run_paper_cases.sh: report written to $out/comparison.md (and comparison.html)"
