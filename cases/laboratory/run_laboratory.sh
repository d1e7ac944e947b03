#!/usr/bin/env bash
# The laboratory's tests at the paper's block and material (MODEL.md, "The laboratory's tests"):
# direct tension, the Brazilian disc and the confinement series (p = 0 ... 140 kPa, about the
# UCS) for case A's homogeneous cohesion, then case B's weak bonds (1%) for a few seeds. Each run
# goes to <runs>/<name>; its small data (summary, decimated curve, break positions) to
# reports/laboratory/<name>/ (extract.py), from which reports/rockdem_report/laboratory.py
# makes the report's section. Resumable: a completed run is skipped, an interrupted one resumed
# from its checkpoint. Two runs at a time, one thread each, under nice.
#
#   bash cases/laboratory/run_laboratory.sh                # every run, into runs/laboratory
#   bash cases/laboratory/run_laboratory.sh --only tension # the runs whose name starts so
#   bash cases/laboratory/run_laboratory.sh --list         # the runs and their settings
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=runs/laboratory data=reports/laboratory rockdem=./build/lib/rockdem only="" list=0 jobs=2
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --data) data=$2; shift 2 ;;
    --rockdem) rockdem=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --list) list=1; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "run_laboratory.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
L=cases/laboratory
# name | case file | --set values (space separated); final strains a little past each drop
table() {
  local b="sample.weak_fraction=0.01"
  echo "tension|$L/tension.toml|"
  echo "brazilian|$L/brazilian.toml|"
  # confinement delays the first failure (p = 0: axial strain 0.0064; p = 25 kPa: 0.0106;
  # about 0.00017 more per kPa) and the membrane keeps the broken sample carrying load after
  # it: each final strain is that estimate plus 0.006, room for the 10% fall that marks the
  # failure. The series reaches p = 140 kPa, about the UCS.
  for p in 0 5000 10000 15000 20000 25000 50000 75000 100000 140000; do
    case $p in 0) f=0.0085 ;; 5000) f=0.0095 ;; 10000) f=0.011 ;; 15000) f=0.0125 ;; 20000) f=0.014 ;;
      25000) f=0.0155 ;; 50000) f=0.021 ;; 75000) f=0.025 ;; 100000) f=0.029 ;; 140000) f=0.036 ;; esac
    echo "confined_p$p|$L/confined.toml|loading.confining_pressure=$p loading.final_strain=$f"
  done
  for s in 1 2 3; do echo "tension_b_seed$s|$L/tension.toml|$b sample.weak_seed=$s"; done
  for s in 1 2 3; do
    echo "confined_p0_b_seed$s|$L/confined.toml|loading.confining_pressure=0 loading.final_strain=0.0085 $b sample.weak_seed=$s"
  done
  for s in 1 2 3; do echo "brazilian_b_seed$s|$L/brazilian.toml|$b sample.weak_seed=$s"; done
  for s in 1 2 3; do
    echo "confined_p50000_b_seed$s|$L/confined.toml|loading.confining_pressure=50000 loading.final_strain=0.021 $b sample.weak_seed=$s"
  done
}
if [ "$list" = 1 ]; then table; exit 0; fi
[ -x "$rockdem" ] || { echo "run_laboratory.sh: $rockdem not built (cmake --build build)" >&2; exit 2; }
mkdir -p "$runs" "$data"
one() {  # one run: skip, resume or start; then its small data
  IFS='|' read -r name toml sets <<<"$1"
  local out="$runs/$name"
  if [ -f "$out/summary.json" ] && grep -q '"status": "completed"' "$out/summary.json"; then
    echo "$name: done"
  elif [ -f "$out/checkpoint.bin" ]; then
    echo "$name: resuming"
    nice "$rockdem" run --resume "$out" --threads 1 --quiet
  else
    local args=()
    for s in $sets; do args+=(--set "$s"); done
    echo "$name: running"
    nice "$rockdem" run "$toml" "${args[@]}" --set "name=\"$name\"" --out "$out" --threads 1 --quiet --force
  fi
  /usr/bin/python3 "$L/extract.py" "$out" "$data/$name"
}
export -f one
export runs data rockdem L
table | { if [ -n "$only" ]; then grep "^$only" || true; else cat; fi; } |
  xargs -d '\n' -P "$jobs" -I{} bash -c 'one "$@"' _ {}
