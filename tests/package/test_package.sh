#!/usr/bin/env bash
# rockdem as a CMake package: install the build into a fresh prefix, build a project outside
# the tree with find_package(rockdem), and check what it computes through the installed
# library: the paper's kr = 2 r0 ks = 1e5 N and I0 = 2/5 m0 r0^2 = 1.12e-3 kg m^2 for case A
# (to the last bits of the products), and the stability bound the installed CLI prints; the
# LICENSE file and the licence the package config names.
# Usage: test_package.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
grep -q "BSD 3-Clause License" "$work/prefix/share/doc/rockdem/LICENSE"  # the licence travels with it
grep -q "Copyright (c) 2026, the rockdem developers" "$work/prefix/share/doc/rockdem/LICENSE"
cmake -S "$src/tests/package/downstream" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
out=$("$work/build/downstream" "$src/cases/case_a.toml" "$work/runs")
test -f "$work/runs/made/by/run_case/summary.json"  # run_case made the folder it was given
check=$("$work/prefix/bin/rockdem" check "$src/cases/case_a.toml")
/usr/bin/python3 - "$out" "$check" <<'PY'
import re, sys
got = dict(line.split() for line in sys.argv[1].splitlines())
kr, i0, bound = float(got["kr"]), float(got["I0"]), float(got["bound"])
assert got["steps"] == got["total"], got  # the small run went to its final strain
assert abs(kr - 2 * 0.05 * 1.0e6) <= 1e-15 * 1e5, kr            # kr = 2 r0 ks (the paper's text)
assert abs(i0 - 0.4 * 1.12 * 0.05 ** 2) <= 1e-15 * 1.12e-3, i0  # solid sphere
printed = float(re.search(r"stable time step bound ([0-9.e+-]+) s", sys.argv[2]).group(1))
assert abs(bound - printed) <= 1e-5 * printed, (bound, printed)  # the CLI prints 6 digits
print(f"downstream: kr {kr} N, I0 {i0} kg m^2, bound {bound} s (CLI {printed} s)")
PY
# the Python module, installed where the interpreter looks under the prefix
if [ -n "$(find "$build/lib/python" -maxdepth 1 -name 'rockdem*.so' 2>/dev/null)" ]; then
  site=$(/usr/bin/python3 -c "import sys, sysconfig; v = sys.version_info; d = 'dist-packages' if sysconfig.get_path('platlib').endswith('dist-packages') else 'site-packages'; print(f'lib/python{v[0]}.{v[1]}/{d}')")
  (cd "$work" && PYTHONPATH="$work/prefix/$site" /usr/bin/python3 -c "
import rockdem, sys
assert rockdem.__file__.startswith(sys.argv[1]), rockdem.__file__
c = rockdem.Case.from_toml(sys.argv[2])
assert c.get('walls.friction') == 0.6
print('installed module', rockdem.__version__, rockdem.__file__)" "$work/prefix" "$src/cases/case_a.toml")
fi
