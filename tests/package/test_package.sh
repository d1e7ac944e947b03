#!/usr/bin/env bash
# rockdem as a CMake package: install the build into a fresh prefix, build a project outside
# the tree with find_package(rockdem) that includes the facade header rockdem/rockdem.hpp
# alone, and check what it computes through the installed library: the paper's kr = 2 r0 ks
# = 1e5 N and I0 = 2/5 m0 r0^2 = 1.12e-3 kg m^2 for case A (to the last bits of the products),
# the stability bound the installed CLI prints, a saved and loaded simulation continuing in the
# same bits, a run into a folder run_into_folder makes; the LICENSE file and the licence the
# package config names; the installed Python module.
# With `shared`, the build is first made here from SOURCE_DIR with BUILD_SHARED_LIBS=ON (the
# library and the CLI only), and the downstream project is configured with GSL, toml11,
# nlohmann-json and pkg-config hidden: a consumer of the shared library needs none of them.
# Usage: test_package.sh BUILD_DIR SOURCE_DIR WORK_DIR [shared]
set -euo pipefail
build=$1 src=$2 work=$3 mode=${4:-static}
rm -rf "$work" && mkdir -p "$work"
hide=()
if [ "$mode" = shared ]; then
  build="$work/shared_build"
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON -DBUILD_TESTING=OFF \
        -DROCKDEM_PYTHON=OFF -DROCKDEM_MPI=OFF "${launcher[@]}" >/dev/null
  cmake --build "$build" -j2 >/dev/null
  hide=(-DCMAKE_DISABLE_FIND_PACKAGE_GSL=ON -DCMAKE_DISABLE_FIND_PACKAGE_toml11=ON
        -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON)
fi
cmake --install "$build" --prefix "$work/prefix" >/dev/null
grep -q "BSD 3-Clause License" "$work/prefix/share/doc/rockdem/LICENSE"  # the licence travels with it
grep -q "Copyright (c) 2026, the rockdem developers" "$work/prefix/share/doc/rockdem/LICENSE"
cmake -S "$src/tests/package/downstream" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE=Release "${hide[@]}" >/dev/null
cmake --build "$work/build" >/dev/null
if [ "$mode" = shared ]; then
  test -n "$(find "$work/prefix" -name 'librockdem.so*' -print -quit)"
  needed=$(readelf -d "$work/build/downstream" | grep NEEDED)
  echo "$needed" | grep -q librockdem.so  # linked to the shared library, not a copy of it
  if echo "$needed" | grep -Eq "libgsl|libxxhash"; then echo "private dependencies linked: $needed"; exit 1; fi
fi
mkdir -p "$work/runs"
out=$("$work/build/downstream" "$src/cases/case_a.toml" "$work/runs")
test -f "$work/runs/made/by/run_into_folder/summary.json"  # the folder was made for the run
check=$("$work/prefix/bin/rockdem" check "$src/cases/case_a.toml")
/usr/bin/python3 - "$out" "$check" <<'PY'
import re, sys
got = dict(line.split() for line in sys.argv[1].splitlines())
kr, i0, bound = float(got["kr"]), float(got["I0"]), float(got["bound"])
assert abs(kr - 2 * 0.05 * 1.0e6) <= 1e-15 * 1e5, kr            # kr = 2 r0 ks (the paper's text)
assert abs(i0 - 0.4 * 1.12 * 0.05 ** 2) <= 1e-15 * 1.12e-3, i0  # solid sphere
printed = float(re.search(r"stable time step bound ([0-9.e+-]+) s", sys.argv[2]).group(1))
assert abs(bound - printed) <= 1e-5 * printed, (bound, printed)  # the CLI prints 6 digits
assert got["step"] == "600" and abs(float(got["time"]) - 600 * 1e-4) <= 1e-18, got  # dt = 1e-4 s
assert float(got["force"]) > 0 and float(got["stress"]) > 0, got  # the walls press on the block
assert got["same_bits"] == "1", "a loaded simulation continues in the bits of the saved one"
assert got["status"] == "completed" and got["steps"] == got["total"], got
print(f"downstream: kr {kr} N, I0 {i0} kg m^2, bound {bound} s (CLI {printed} s), save/load same bits")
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
