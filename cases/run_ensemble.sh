#!/usr/bin/env bash
# Case B as an ensemble: runs case B for several weak-bond seeds (sample.weak_seed) into
# <runs>/case_b_seed<N>, then regenerates the report (reports/make_report.py), whose section 5
# gives the mean and standard deviation of peak stress, drop strain and B/A.
#
#   bash cases/run_ensemble.sh                       # seeds 1..10, 2 threads, into runs/
#   bash cases/run_ensemble.sh --seeds 20 --first-seed 101 --threads 4
#   options for a quick test of the code path (not the paper's case):
#   bash cases/run_ensemble.sh --runs /tmp/ens --seeds 2 --grid 5,5,11 --final-strain 0.002 --no-report
#
# Each full run takes about 1-2 min with 1 thread on a 2-core machine shared with other jobs
# (held rotation, measured 2026-12-20).
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=10 first=1 threads=2 runs=runs base=cases/case_b.toml rockdem=./build/lib/rockdem
grid="" final="" cohesion="" report=1 reportout=reports
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --first-seed) first=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --base) base=$2; shift 2 ;;
    --rockdem) rockdem=$2; shift 2 ;;
    --grid) grid=$2; shift 2 ;;
    --final-strain) final=$2; shift 2 ;;
    --cohesion) cohesion=$2; shift 2 ;;
    --report-out) reportout=$2; shift 2 ;;
    --no-report) report=0; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "run_ensemble.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
if [ ! -x "$rockdem" ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j "$(nproc)" --target rockdem_cli
fi
mkdir -p "$runs/ensemble_cases"
for ((s = first; s < first + seeds; s++)); do
  toml="$runs/ensemble_cases/case_b_seed$s.toml"
  sed -e "s/^name = .*/name = \"case_b_seed$s\"/" -e "s/^weak_seed = [0-9]*/weak_seed = $s/" "$base" > "$toml"
  [ -n "$grid" ] && sed -i -e "s/^grid = .*/grid = [${grid//,/, }]/" "$toml"
  if [ -n "$final" ]; then  # shorter run: keep only the snapshot strains it reaches
    sed -i -e "s/^final_strain = [0-9.eE+-]*/final_strain = $final/" "$toml"
    snaps=$(awk -v f="$final" -F'[][]' '/^snapshot_strains/ {n = split($2, a, ","); s = "";
      for (i = 1; i <= n; i++) if (a[i] + 0 <= f + 0) s = s (s == "" ? "" : ", ") (a[i] + 0);
      print (s == "" ? f : s) }' "$toml")
    sed -i -e "s/^snapshot_strains = .*/snapshot_strains = [$snaps]/" "$toml"
  fi
  [ -n "$cohesion" ] && sed -i -e "s/^cohesion = [0-9.eE+-]*/cohesion = $cohesion/" "$toml"
  echo "run_ensemble.sh: seed $s -> $runs/case_b_seed$s"
  "$rockdem" run "$toml" --out "$runs/case_b_seed$s" --threads "$threads" --force --quiet
done
if [ "$report" = 1 ]; then
  /usr/bin/python3 reports/make_report.py --runs "$runs" --out "$reportout"
fi
