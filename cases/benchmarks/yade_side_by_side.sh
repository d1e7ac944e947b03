#!/usr/bin/env bash
# yade_side_by_side.sh: time per step of the case A sample (4163 spheres, fcc, cohesive) in
# YADE (Debian's `yade`, stock CohFrictMat model) and in rockdem, same number of steps, same
# dt, 2 threads, alternating ROUNDS times; prints each time per step and the ratio of the
# minima. A user's comparison; not run in CI.
#   usage: cases/benchmarks/yade_side_by_side.sh [ROCKDEM_BINARY] [STEPS] [ROUNDS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${1:-$root/build/lib/rockdem}"
steps="${2:-2000}"
rounds="${3:-3}"
if ! command -v yade > /dev/null; then
  echo "installing Debian's yade" >&2
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq yade
fi
yade_us=() ; dem_us=()
for r in $(seq "$rounds"); do
  y=$(cd "$here" && yade -n -x -j2 yade_fcc_cohesive.py "$steps" 2>/dev/null | grep '^YADE bodies')
  echo "round $r: $y"
  yade_us+=("$(echo "$y" | sed 's/.*us_per_step \([0-9.]*\).*/\1/')")
  d=$("$bin" bench "$root/cases/case_a.toml" --steps "$steps" --no-scale 2>/dev/null | awk '$1 == 2 && NF == 7 {print}')
  us=$(echo "$d" | awk -v s="$steps" '{printf "%.3f", 1e6 * $4 / s}')
  echo "round $r: rockdem 2 threads: $d  -> us_per_step $us"
  dem_us+=("$us")
done
printf '%s\n' "${yade_us[@]}" | sort -g | head -1 > /tmp/yade_min.$$
printf '%s\n' "${dem_us[@]}" | sort -g | head -1 > /tmp/dem_min.$$
ymin=$(cat /tmp/yade_min.$$); dmin=$(cat /tmp/dem_min.$$); rm -f /tmp/yade_min.$$ /tmp/dem_min.$$
awk -v y="$ymin" -v d="$dmin" 'BEGIN {printf "min time per step: YADE %.1f us, rockdem %.1f us; YADE / rockdem = %.2f\n", y, d, y / d}'
